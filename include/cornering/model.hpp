// A vehicle together with the modelling choices: tyre model, differential and
// whether the yaw moment Mz2 takes part in the load transfer.
#pragma once

#include "cornering/tyre.hpp"
#include "cornering/vehicle.hpp"

#include <optional>

namespace cornering {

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
};

/// An immutable vehicle + options, with its derived quantities computed once.
class Model {
 public:
  explicit Model(Vehicle vehicle, const ModelOptions& options = {})
      : vehicle_(std::move(vehicle)),
        derived_(derive(vehicle_)),
        tyre_(options.tyre),
        mz2_load_coupling_(options.mz2_load_coupling) {
    if (options.differential) vehicle_.differential = *options.differential;
  }

  const Vehicle& vehicle() const { return vehicle_; }
  const DerivedQuantities& derived() const { return derived_; }
  TyreModel tyre() const { return tyre_; }
  Differential differential() const { return vehicle_.differential; }
  bool mz2_load_coupling() const { return mz2_load_coupling_; }

 private:
  Vehicle vehicle_;
  DerivedQuantities derived_;
  TyreModel tyre_;
  bool mz2_load_coupling_;
};

}  // namespace cornering
