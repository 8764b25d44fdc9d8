// A Model: the vehicle's derived quantities and its axles' tyre models, built once.
#include "cornering/vehicle/model.hpp"

#include "cornering/vehicle/vehicle_file.hpp"
#include "cornering/drivetrain/differential_law.hpp"
#include "cornering/error.hpp"

#include "cornering/internal/tyres/tyre_models.hpp"

#include <cmath>
#include <stdexcept>

namespace cornering {

std::string ModelRange::invalid_reason() const {
  for (double x : {max_abs_beta, max_abs_delta, max_abs_xi, max_speed}) {
    if (!(x > 0.0) || !std::isfinite(x)) return "the bounds on beta, delta, xi and u must be finite and > 0";
  }
  return {};
}

DerivedQuantities derive(const Vehicle& v) {
  const BodyParameters& b = v.body;
  DerivedQuantities q;
  q.l = b.cg_to_front_axle + b.cg_to_rear_axle;
  q.Fz0_1 = b.mass * v.gravity * b.cg_to_rear_axle / (2.0 * q.l);   // section 5
  q.Fz0_2 = b.mass * v.gravity * b.cg_to_front_axle / (2.0 * q.l);  // section 5
  const double d1 = v.front_axle.roll_centre_height;
  const double d2 = v.rear_axle.roll_centre_height;
  const double kr1 = v.front_axle.roll_stiffness;  // (k1, k2 are the tyres' load sensitivities)
  const double kr2 = v.rear_axle.roll_stiffness;
  q.d = (d1 * b.cg_to_rear_axle + d2 * b.cg_to_front_axle) / q.l;
  q.roll_stiffness = kr1 + kr2;
  // eq. (17)
  q.B1 = (d1 * b.cg_to_rear_axle / q.l + (b.cg_height - q.d) * kr1 / q.roll_stiffness) / v.front_axle.track;
  q.B2 = (d2 * b.cg_to_front_axle / q.l + (b.cg_height - q.d) * kr2 / q.roll_stiffness) / v.rear_axle.track;
  // eq. (15): linear tyre about the static load, through the tyre seam
  const SlipStiffness front = slip_stiffness(v.front_tyre, q.Fz0_1);
  const SlipStiffness rear = slip_stiffness(v.rear_tyre, q.Fz0_2);
  q.C1 = front.lateral;
  q.C2 = rear.lateral;
  q.k1 = front.lateral_load_sensitivity;
  q.k2 = rear.lateral_load_sensitivity;
  const double t2 = v.rear_axle.track;
  q.A = q.C2 * t2 * t2 / 2.0;            // eq. (25)
  q.Cc = q.k2 * q.B2 * b.mass * t2;      // eq. (25), the paper's C
  const double twolC1C2 = 2.0 * q.l * q.C1 * q.C2;
  q.K0 = b.mass * (q.C2 * b.cg_to_rear_axle - q.C1 * b.cg_to_front_axle) / twolC1C2;  // eq. (33)
  q.G = -(q.C1 + q.C2) * q.Cc / twolC1C2;  // eq. (32)
  q.F = (q.C1 + q.C2) * q.A / twolC1C2;    // eq. (32)
  return q;
}

namespace detail {

AxleTyre make_axle_tyre(TyreModel model, const TyreSpec& spec, double Fz0, double C0, double k) {
  switch (model) {
    case TyreModel::linear: return LinearTyre{C0, k, Fz0, spec};
    case TyreModel::linear_first_order: return LinearFirstOrderTyre{C0, k, spec};
    case TyreModel::magic_formula: break;
  }
  switch (spec.kind) {
    case TyreKind::property_file:
      if (!spec.property) throw OptionsError("a property-file tyre without its coefficients");
      return MagicFormulaFileTyre{spec.property, spec.camber, spec.pressure(), spec.combined_slip};
    case TyreKind::custom:
      if (!spec.custom) throw OptionsError("a custom tyre without its model");
      return CustomTyre{spec.custom, spec.camber, spec.custom->lift_load()};
    case TyreKind::isotropic_magic_formula: break;
  }
  return IsotropicMagicFormulaTyre{spec.isotropic};
}

}  // namespace detail

namespace {

/// A value cast into an enum that names none of its values (static_cast<Differential>(3)).
[[noreturn]] void out_of_range(const char* what, int value, const char* expected) {
  throw OptionsError(std::string("Model: ") + what + " " + std::to_string(value) +
                              " is not one of its values (" + expected + ")");
}

/// Every modelling choice a Model takes names a value of its enum.
void check_enums(const Vehicle& v, const ModelOptions& o) {
  const int tyre = static_cast<int>(o.tyre);
  if (tyre < 0 || tyre > static_cast<int>(TyreModel::linear_first_order)) {
    out_of_range("the tyre model", tyre, "magic_formula, linear, linear_first_order");
  }
  const Differential d = o.differential.value_or(v.differential);
  const int diff = static_cast<int>(d);
  if (diff < 0 || diff > static_cast<int>(Differential::custom)) {
    out_of_range("the differential", diff, "locked, open, limited_slip, custom");
  }
  if (o.kinematics) {
    const int k = static_cast<int>(*o.kinematics);
    if (k < 0 || k > static_cast<int>(SlipKinematics::exact)) out_of_range("the slip kinematics", k, "linear, exact");
  }
  const int s = static_cast<int>(o.stability);
  if (s < 0 || s > static_cast<int>(StabilityCriterion::spin_held)) {
    out_of_range("the stability criterion", s, "motion, spin_held");
  }
  for (const auto& [axle, spec] : {std::pair<const char*, const TyreSpec*>{"the front tyre's kind", &v.front_tyre},
                                   {"the rear tyre's kind", &v.rear_tyre}}) {
    const int kind = static_cast<int>(spec->kind);
    if (kind < 0 || kind > static_cast<int>(TyreKind::custom)) {
      out_of_range(axle, kind, "isotropic_magic_formula, property_file, custom");
    }
    if (spec->kind == TyreKind::custom && !spec->custom) {
      throw OptionsError(std::string("Model: ") + (axle[4] == 'f' ? "front_tyre" : "rear_tyre") +
                                  ": a custom tyre (TyreKind::custom) needs its model in TyreSpec::custom");
    }
  }
}

}  // namespace

Model::Model(Vehicle vehicle, const ModelOptions& options)
    : vehicle_((check_enums(vehicle, options), std::move(vehicle))),
      tyre_(options.tyre),
      mz2_load_coupling_(options.mz2_load_coupling),
      range_(options.range),
      stability_(options.stability),
      kinematics_(options.kinematics.value_or(
          vehicle_.front_tyre.kind == TyreKind::property_file || vehicle_.rear_tyre.kind == TyreKind::property_file
              ? SlipKinematics::exact
              : SlipKinematics::linear)) {
  const std::string why = range_.invalid_reason();
  if (!why.empty()) throw OptionsError("ModelRange: " + why);
  if (options.pitch_transfer != PitchTransfer::paper && options.pitch_transfer != PitchTransfer::full) {
    throw OptionsError("ModelOptions: the pitch transfer " + std::to_string(static_cast<int>(options.pitch_transfer)) +
                       " is not one of PitchTransfer's values (paper, full)");
  }
  pitch_transfer_ = options.pitch_transfer;
  longitudinal_ = options.longitudinal || pitch_transfer_ == PitchTransfer::full;
  if (options.differential) vehicle_.differential = *options.differential;
  // Valid by construction: a vehicle built in code is checked as a file is
  // (physical ranges, cross-checks, finite derived quantities; not the
  // plausible scale of a road vehicle, which a study may leave on purpose),
  // so that a negative mass is refused here and not met later as a wheel
  // that lifts.
  validate(vehicle_, "vehicle \"" + vehicle_.name + "\"", /*plausible_scale=*/false);
  if (vehicle_.differential == Differential::custom) {
    if (!vehicle_.differential_law) {
      throw OptionsError(vehicle_.name + ": a custom differential (Differential::custom) needs its law in "
                                  "Vehicle::differential_law");
    }
    const DifferentialLaw& law = *vehicle_.differential_law;
    const int n = law.regimes();
    if (n < 1 || n > 1000 || law.start_regime() < 0 || law.start_regime() >= n) {
      throw OptionsError(vehicle_.name + ": the differential law " + law.name() + " has " +
                                  std::to_string(n) + " regimes and starts in regime " +
                                  std::to_string(law.start_regime()) +
                                  ": it needs 1 to 1000 and a start regime among them");
    }
  }
  derived_ = derive(vehicle_);
  const DerivedQuantities& q = derived_;
  tyres_ = std::make_shared<const detail::AxleTyres>(
      detail::AxleTyres{detail::make_axle_tyre(tyre_, vehicle_.front_tyre, q.Fz0_1, q.C1, q.k1),
                        detail::make_axle_tyre(tyre_, vehicle_.rear_tyre, q.Fz0_2, q.C2, q.k2)});
}

}  // namespace cornering
