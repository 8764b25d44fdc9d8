// The registry of differential policies (internal): one file per policy, one
// line in the list below. Everything that dispatches on the model's
// differential (the solver, the continuation, the stability test, the tests)
// goes through with_differential or PerPolicy, so nothing else changes when a
// differential is added.
#pragma once

#include "cornering/internal/drivetrain/differential_custom.hpp"
#include "cornering/error.hpp"
#include "cornering/internal/drivetrain/differential_limited_slip.hpp"
#include "cornering/internal/drivetrain/differential_locked.hpp"
#include "cornering/internal/drivetrain/differential_open.hpp"
#include "cornering/internal/drivetrain/quasi_steady.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace cornering::detail {

template <class... P>
struct PolicyList {};

/// Every differential policy. The last, a user's law, calls through the
/// virtual DifferentialLaw interface.
using DifferentialPolicies =
    PolicyList<LockedDifferential, OpenDifferential, LimitedSlipDifferential, CustomDifferential>;

namespace policy_detail {

/// A value cast into Differential that names none of its values.
[[noreturn]] inline void unknown_differential(Differential d) {
  throw OptionsError("the differential " + std::to_string(static_cast<int>(d)) +
                              " is not one of Differential's values (locked, open, limited_slip, custom)");
}

template <class F, class P, class... Rest>
decltype(auto) dispatch(Differential d, F&& f) {
  if constexpr (sizeof...(Rest) == 0) {
    if (d != P::kind) unknown_differential(d);
    return std::forward<F>(f)(P{});
  } else {
    if (d == P::kind) return std::forward<F>(f)(P{});
    return dispatch<F, Rest...>(d, std::forward<F>(f));
  }
}

template <class F, class... P>
decltype(auto) dispatch_list(Differential d, F&& f, PolicyList<P...>) {
  return dispatch<F, P...>(d, std::forward<F>(f));
}

template <template <class> class Tmpl, class List>
struct Variant;
template <template <class> class Tmpl, class... P>
struct Variant<Tmpl, PolicyList<P...>> {
  using type = std::variant<std::unique_ptr<Tmpl<P>>...>;
};
/// Every policy and its quasi-steady form (docs/model.md section 15).
template <template <class> class Tmpl, class List>
struct ModelVariant;
template <template <class> class Tmpl, class... P>
struct ModelVariant<Tmpl, PolicyList<P...>> {
  using type = std::variant<std::unique_ptr<Tmpl<P>>..., std::unique_ptr<Tmpl<QuasiSteady<P>>>...>;
};

}  // namespace policy_detail

/// Calls f(Policy{}) for the policy of differential `d` and returns its result
/// (f must return the same type for every policy). Throws OptionsError
/// for a value that is none of Differential's.
template <class F>
decltype(auto) with_differential(Differential d, F&& f) {
  return policy_detail::dispatch_list(d, std::forward<F>(f), DifferentialPolicies{});
}

/// std::variant<std::unique_ptr<Tmpl<Policy>>...> over every policy: one
/// solver engine (or driver) whichever differential a model has.
template <template <class> class Tmpl>
using PerPolicy = typename policy_detail::Variant<Tmpl, DifferentialPolicies>::type;

/// A PerPolicy holding a new Tmpl<Policy of d>(args...).
template <template <class> class Tmpl, class... Args>
PerPolicy<Tmpl> make_per_policy(Differential d, Args&&... args) {
  return with_differential(d, [&](auto policy) -> PerPolicy<Tmpl> {
    return std::make_unique<Tmpl<decltype(policy)>>(std::forward<Args>(args)...);
  });
}

/// The policy of a model: its differential's, in its quasi-steady form when
/// the model is the longitudinal one (ModelOptions::longitudinal): calls
/// f(Policy{}) and returns its result.
template <class F>
decltype(auto) with_model_policy(const Model& model, F&& f) {
  if (model.longitudinal()) {
    return with_differential(model.differential(), [&](auto policy) -> decltype(auto) {
      return std::forward<F>(f)(QuasiSteady<decltype(policy)>{});
    });
  }
  return with_differential(model.differential(), std::forward<F>(f));
}

/// std::variant<std::unique_ptr<Tmpl<Policy>>...> over every policy and its
/// quasi-steady form.
template <template <class> class Tmpl>
using PerModelPolicy = typename policy_detail::ModelVariant<Tmpl, DifferentialPolicies>::type;

/// A PerModelPolicy holding a new Tmpl<the model's policy>(args...).
template <template <class> class Tmpl, class... Args>
PerModelPolicy<Tmpl> make_model_policy(const Model& model, Args&&... args) {
  return with_model_policy(model, [&](auto policy) -> PerModelPolicy<Tmpl> {
    return std::make_unique<Tmpl<decltype(policy)>>(std::forward<Args>(args)...);
  });
}

}  // namespace cornering::detail
