// Transient simulation: the equations of motion (docs/model.md section 10)
// integrated by SUNDIALS CVODE (BDF, the exact AD Jacobian), with simple
// driver models, for the standard tests of ISO 4138 (steady-state circular
// driving: slow ramps) and ISO 7401 (step steer).
#pragma once

#include "cornering/vehicle/model.hpp"
#include "cornering/steady_state/steady_state.hpp"

#include <atomic>
#include <cstddef>
#include <functional>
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
  /// Step steer (held = u [m/s]), ISO 7401: from the steady state at
  /// step_from_ay at that speed (0: straight running) the steer angle moves by
  /// step_steer from that state's steer angle, linearly over step_time, and
  /// is held there; the driver holds the speed (the ramps' PI speed
  /// controller on the drive torque), so that the run can settle to the
  /// steady state at that speed and the final steer angle, which the
  /// response is measured against (StepResponse). ISO 7401 holds the
  /// throttle instead: then the speed decays for tens of seconds and the
  /// "final" yaw rate depends on when the run ends.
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
  double step_steer = 0.0;     ///< step steer: the change of the steer angle [rad] (not 0)
  double step_time = 0.05;     ///< step steer: the time the steer takes to change (its rise time) [s]
  /// Step steer: the steady state the run starts from [m/s^2] (its sign the
  /// turn's); 0, straight running.
  double step_from_ay = 0.0;
  /// Step steer: the response has settled when its yaw rate stays within
  /// settle_band of the steady change |r_ss - r0| of every sample of the last
  /// settle_time seconds of the run, all after the steer has stopped moving.
  double settle_band = 0.01;
  double settle_time = 1.0;  ///< [s]
  double perturbation = 1e-3;  ///< hold: the sideslip added to the steady state [rad]
  /// Stop when |ay| reaches this [m/s^2]; infinite: no such end. A ramp's
  /// must be above |ay_start|, where it starts.
  double ay_end = std::numeric_limits<double>::infinity();
  double max_time = 300.0;     ///< stop at this time [s]
  double output_interval = 0.05;  ///< time between samples [s]
  /// Loss of control: |beta| beyond this [rad], or the curvature more than
  /// this fraction away from its reference (the ramps that hold one).
  double max_abs_beta = 0.3;
  double max_curvature_error = 0.5;
  double relative_tolerance = 1e-8;  ///< CVODE's; the absolute ones are scaled per state
  /// Checked at every sample: when it becomes true the run stops (the samples
  /// made so far have been handed over).
  const std::atomic<bool>* cancel = nullptr;

  /// Why the options are unusable, or empty.
  std::string invalid_reason() const;
};

/// The length of a test that `cornering simulate` (and the Python module)
/// runs when none is given [s]: a ramp long enough to pass the tyres' limit
/// with a margin (15 m/s^2 of ay at `ramp_ay`, and 10 s), never beyond 1e5 s
/// (a very slow ramp is cut there); a step steer 5 s.
double default_max_time(SimulationTest test, double ramp_ay);
/// The time between samples when none is given [s]: 0.002 for a step steer
/// (its response time is tens of milliseconds), else 0.05.
double default_output_interval(SimulationTest test);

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

/// A step steer's characteristic values (ISO 7401), measured on the changes
/// from the start state (straight running, or the steady turn the step
/// starts from), against the steady state of the same car at the same speed
/// and the final steer angle (CurveTracer::solve_on_branch at that steer
/// angle), never against the run's last sample. With the yaw rate r(t), its
/// start value r0 and the steady value r_ss, the response is
/// x(t) = (r(t) - r0) / (r_ss - r0), and the time origin t50 the instant at
/// which the steer has made half its change (step_time / 2):
/// - response time: from t50 to the first time x reaches 0.9 (interpolated
///   linearly between the two samples around it);
/// - peak response time: from t50 to the largest x of the run (its sample);
/// - overshoot: x_peak - 1 = (r_peak - r_ss) / (r_ss - r0), 0 when the
///   response never passes its steady value (and then no peak time).
/// They are measured only when the run settled to that steady state (see
/// SimulationOptions::settle_band): not after a loss of control, a drift to
/// another state, a run too short, or where no steady state exists at the
/// final steer angle (beyond the limit); `why_not` says which.
struct StepResponse {
  bool measured = false;
  std::string why_not;  ///< one line for a person when not measured
  /// The steady state at the final steer angle; meaningful when steady_found.
  SteadyState steady;
  bool steady_found = false;
  double yaw_rate_start = std::numeric_limits<double>::quiet_NaN();   ///< r0 [rad/s]
  double yaw_rate_steady = std::numeric_limits<double>::quiet_NaN();  ///< r_ss [rad/s]
  double response_time = std::numeric_limits<double>::quiet_NaN();       ///< [s]
  double peak_response_time = std::numeric_limits<double>::quiet_NaN();  ///< [s]; NaN without overshoot
  double overshoot = std::numeric_limits<double>::quiet_NaN();           ///< [-]
};

/// A run: why it stopped, its first and last samples, and for a step steer
/// the response's characteristics. simulate() with a sink hands every sample
/// to the sink and keeps none (`samples` stays empty); without one, every
/// sample is kept in `samples`.
struct SimulationResult {
  std::vector<SimulationSample> samples;  ///< every sample, by simulate(model, options) only
  std::size_t sample_count = 0;           ///< how many samples the run made
  SimulationSample first, last;           ///< the first and the last (when sample_count > 0)
  SimulationStop stop = SimulationStop::start_failed;
  std::string message;  ///< one line for a person
  long steps = 0;       ///< CVODE's internal steps
  StepResponse response;  ///< step steer only
  /// True when the run ended as asked (time, ay reached, loss of control).
  bool complete() const;
};

/// Receives each sample of a run as it is made, in time order. It may throw
/// (a write that failed, say): the run stops and the exception propagates.
using SimulationSink = std::function<void(const SimulationSample&)>;

/// Runs one test on `model`, handing each sample to `sink` as it is made:
/// the memory a run takes does not grow with its length. Throws
/// OptionsError for bad options.
SimulationResult simulate(const Model& model, const SimulationOptions& options, const SimulationSink& sink);

/// The same, keeping every sample in the result's `samples`: for short runs
/// (each sample is about 170 bytes: 1e6 of them take 170 MB).
SimulationResult simulate(const Model& model, const SimulationOptions& options);

}  // namespace cornering
