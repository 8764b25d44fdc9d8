// A vehicle together with the modelling choices: tyre model, differential,
// whether the yaw moment Mz2 takes part in the load transfer, and the range
// of states the model describes.
#pragma once

#include "cornering/drivetrain/differential.hpp"
#include "cornering/vehicle/model_range.hpp"
#include "cornering/tyres/tyre.hpp"
#include "cornering/vehicle/vehicle.hpp"

#include <memory>
#include <optional>
#include <string>

namespace cornering {

namespace detail {
struct AxleTyres;
}

/// How a steady state is judged stable (docs/model.md section 10).
enum class StabilityCriterion {
  /// The equations of motion linearised with the steer angle and the drive
  /// torque held (the driver holds wheel and throttle): every eigenvalue has a
  /// negative real part.
  motion,
  /// Sideslip and yaw only, with the forward speed and the rear axle speed
  /// held: an infinitely heavy driveline. Optimistic: it misses the slow
  /// oscillatory mode in which the forward speed takes part.
  spin_held,
};

/// How the tyres' slips follow from the motion (docs/model.md sections 3 and 11).
enum class SlipKinematics {
  /// The paper's linearised slips, eq. (9), small angles (sin delta = delta).
  linear,
  /// The wheel-centre velocities of each wheel, slip angles atan(Vy/Vx) and
  /// practical longitudinal slips (omega R - Vx)/Vx, the front forces turned by
  /// delta with its sine and cosine.
  exact,
};

/// The command-line spelling: "linear" or "exact".
inline std::string_view to_string(SlipKinematics k) { return k == SlipKinematics::exact ? "exact" : "linear"; }

/// Which longitudinal load transfer (pitch) the loads take (docs/model.md
/// section 15).
enum class PitchTransfer {
  /// The paper's: m ax h / l, none at ax = 0 (the transfer of -m v r and of
  /// the drag neglected).
  paper,
  /// The full pitch balance: (m (ax - u^2 beta rho) h + Fa h_a) / l, with the
  /// drag Fa at its own height h_a (body.drag_height). Not zero at ax = 0.
  full,
};
/// The command-line spelling: "paper" or "full".
inline std::string_view to_string(PitchTransfer p) { return p == PitchTransfer::full ? "full" : "paper"; }

/// Modelling choices; defaults give the paper's full nonlinear model.
struct ModelOptions {
  /// ModelOptions{} is the full model; ModelOptions{TyreModel::linear} another tyre.
  ModelOptions(TyreModel tyre_model = TyreModel::magic_formula,
               std::optional<Differential> differential_override = std::nullopt, bool coupling = true)
      : tyre(tyre_model), differential(differential_override), mz2_load_coupling(coupling) {}

  TyreModel tyre = TyreModel::magic_formula;
  /// Overrides the vehicle's differential when set.
  std::optional<Differential> differential;
  /// Keep the Mz2 terms of the load transfer, eq. (16); false gives the
  /// paper's "simpler model" dFz_i = m B_i ay.
  bool mz2_load_coupling = true;
  /// The states the model describes.
  ModelRange range;
  /// How the `stable` of a steady state is decided.
  StabilityCriterion stability = StabilityCriterion::motion;
  /// The slips: empty for the default, linear with the paper's tyres and
  /// exact when an axle has a tyre property file.
  std::optional<SlipKinematics> kinematics;
  /// The quasi-steady model of docs/model.md section 15: a longitudinal
  /// acceleration ax (Manoeuvre::ax, the g-g rays), the front wheels' slips
  /// and forces, the drive and braking regimes. Needed for ax != 0; at ax = 0
  /// it gives the paper's states (to rounding), with the columns of section 15.
  bool longitudinal = false;
  /// The pitch balance; PitchTransfer::full needs (and implies) `longitudinal`.
  PitchTransfer pitch_transfer = PitchTransfer::paper;
};

/// An immutable vehicle + options, with its derived quantities and its tyre
/// models built once. Cheap to copy (the tyres are shared).
class Model {
 public:
  /// Valid by construction: throws VehicleFileError (a cornering::Error) for
  /// a vehicle that validate() refuses (a negative mass, a limited-slip
  /// differential without its parameters, a custom tyre without its model,
  /// Differential::custom without Vehicle::differential_law, ...; checked as
  /// validate(vehicle, source, false): without the plausible scale of a road
  /// vehicle, which a study may leave), OptionsError for unusable options
  /// (ModelRange, an enum value outside its enum) and a law whose regimes
  /// are not usable. A Model is
  /// immutable: one may be shared by any number of threads, each with its
  /// own solver, tracer or map builder (which hold the solver memory).
  explicit Model(Vehicle vehicle, const ModelOptions& options = {});

  const Vehicle& vehicle() const { return vehicle_; }
  const DerivedQuantities& derived() const { return derived_; }
  TyreModel tyre() const { return tyre_; }
  Differential differential() const { return vehicle_.differential; }
  /// The law of Differential::custom (null for the built-in differentials).
  const DifferentialLaw* differential_law() const {
    return vehicle_.differential == Differential::custom ? vehicle_.differential_law.get() : nullptr;
  }
  bool mz2_load_coupling() const { return mz2_load_coupling_; }
  const ModelRange& range() const { return range_; }
  StabilityCriterion stability() const { return stability_; }
  SlipKinematics kinematics() const { return kinematics_; }
  bool exact_kinematics() const { return kinematics_ == SlipKinematics::exact; }
  /// The quasi-steady model of section 15 (longitudinal, or full pitch).
  bool longitudinal() const { return longitudinal_; }
  PitchTransfer pitch_transfer() const { return pitch_transfer_; }
  /// The tyre models of the two axles (internal: cornering/internal/tyres/tyre_models.hpp).
  const detail::AxleTyres& axle_tyres() const { return *tyres_; }

 private:
  Vehicle vehicle_;
  DerivedQuantities derived_;
  TyreModel tyre_;
  bool mz2_load_coupling_;
  bool longitudinal_ = false;
  PitchTransfer pitch_transfer_ = PitchTransfer::paper;
  ModelRange range_;
  StabilityCriterion stability_;
  SlipKinematics kinematics_;
  std::shared_ptr<const detail::AxleTyres> tyres_;
};

}  // namespace cornering
