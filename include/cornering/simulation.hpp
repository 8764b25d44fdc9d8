// Transient simulation: the equations of motion (docs/model.md section 10)
// integrated by SUNDIALS CVODE (BDF, the exact AD Jacobian), with simple
// driver models, for the standard tests of ISO 4138 (steady-state circular
// driving: slow ramps) and ISO 7401 (step steer).
#pragma once

#include "cornering/model.hpp"
#include "cornering/steady_state.hpp"

#include <atomic>
#include <limits>
#include <string>
#include <vector>

namespace cornering {

/// Which test a simulation drives.
enum class SimulationTest {
  /// Constant radius R (held = R [m]): the speed raised slowly so that ay
  /// grows at ramp_ay; a path controller on the steer angle keeps 1/R.
  ramp_radius,
  /// Constant steer angle (held = delta [rad]): the speed raised slowly so
  /// that ay grows at ramp_ay.
  ramp_steer,
  /// Constant speed (held = u [m/s]): the steer raised slowly (a curvature
  /// controller) so that ay grows at ramp_ay.
  ramp_speed,
  /// Step steer (held = u [m/s]) from straight running at that speed: the
  /// steer angle goes to step_steer over step_time, the drive torque is held.
  step_steer,
  /// The free response (held = u [m/s]): from the steady state at ay_start at
  /// that speed, moved by `perturbation` in sideslip, with the steer angle and
  /// the drive torque held at their steady values: the stability verdict in time.
  hold,
};

/// What to simulate and when to stop. SI units and radians.
struct SimulationOptions {
  SimulationTest test = SimulationTest::ramp_radius;
  double held = 35.0;          ///< R [m], delta [rad] or u [m/s], by the test
  double ramp_ay = 0.1;        ///< ramps: the rate of ay [m/s^2 per s] (> 0)
  double ay_start = 0.5;       ///< ramps: the steady state the run starts from [m/s^2]
  double step_steer = 0.0;     ///< step steer: the final steer angle [rad]
  double step_time = 0.05;     ///< step steer: the time the steer takes to get there [s]
  double perturbation = 1e-3;  ///< hold: the sideslip added to the steady state [rad]
  /// Stop when |ay| reaches this [m/s^2] (ramps); empty: no such end.
  double ay_end = std::numeric_limits<double>::infinity();
  double max_time = 300.0;     ///< stop at this time [s]
  double output_interval = 0.05;  ///< time between samples [s]
  /// Loss of control: |beta| beyond this [rad], or the curvature more than
  /// this fraction away from its reference (the ramps that hold one).
  double max_abs_beta = 0.3;
  double max_curvature_error = 0.5;
  double relative_tolerance = 1e-8;  ///< CVODE's; the absolute ones are scaled per state
  /// Checked at every sample: when it becomes true the run stops, keeping the samples.
  const std::atomic<bool>* cancel = nullptr;

  /// Why the options are unusable, or empty.
  std::string invalid_reason() const;
};

/// One sample of a run. SI units and radians.
struct SimulationSample {
  double t = 0.0;          ///< time [s]
  double u = 0.0, v = 0.0, r = 0.0;  ///< forward and lateral speed [m/s], yaw rate [rad/s]
  double omega21 = 0.0, omega22 = 0.0;  ///< rear wheel spins [rad/s] (equal with the wheels locked)
  double delta = 0.0;      ///< steer angle [rad]
  double torque = 0.0;     ///< drive torque T [N m]
  double ay = 0.0;         ///< lateral acceleration (Fy1 + Fy2) / m [m/s^2]
  double beta = 0.0, rho = 0.0;  ///< v / u [rad], r / u [1/m]
  double xi21 = 0.0, xi22 = 0.0;  ///< eq. (7) [-]
  double Mz2 = 0.0;        ///< eq. (4) [N m]
  double Fz11 = 0.0, Fz12 = 0.0, Fz21 = 0.0, Fz22 = 0.0;  ///< loads [N]
  double delta_minus_l_rho = 0.0;  ///< the handling-diagram ordinate [rad]
};

/// How a run ended.
enum class SimulationStop {
  max_time,         ///< the time bound
  ay_reached,       ///< |ay| reached ay_end
  loss_of_control,  ///< |beta| or the curvature error passed its bound
  start_failed,     ///< no steady state to start from
  integration_failed,  ///< CVODE failed (a message says why)
  interrupted,      ///< the cancel flag was raised
  invalid_request,  ///< bad options
};
std::string_view to_string(SimulationStop s);

/// A run: its samples, why it stopped, and for a step steer the response's
/// characteristics.
struct SimulationResult {
  std::vector<SimulationSample> samples;
  SimulationStop stop = SimulationStop::start_failed;
  std::string message;  ///< one line for a person
  long steps = 0;       ///< CVODE's internal steps
  /// Step steer: time from the middle of the steer input to 90 % of the
  /// final yaw rate [s], and the yaw rate's overshoot [-]; NaN otherwise.
  double yaw_rate_response_time = std::numeric_limits<double>::quiet_NaN();
  double yaw_rate_overshoot = std::numeric_limits<double>::quiet_NaN();
  /// True when the run ended as asked (time, ay reached, loss of control).
  bool complete() const;
};

/// Runs one test on `model`. Throws std::invalid_argument for bad options.
SimulationResult simulate(const Model& model, const SimulationOptions& options);

}  // namespace cornering
