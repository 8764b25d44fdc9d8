// The g-g envelope (gg.hpp): each ray a handling curve of the quasi-steady
// model to its first fold, on the library's continuation.
#include "cornering/gg/gg.hpp"
#include "cornering/error.hpp"
#include "cornering/steady_state/solver.hpp"

#include <cmath>

namespace cornering {

std::string_view to_string(GgEnd e) {
  switch (e) {
    case GgEnd::fold: return "fold";
    case GgEnd::physical_limit: return "physical-limit";
    case GgEnd::outside_range: return "outside-range";
    case GgEnd::not_converged: return "not-converged";
    case GgEnd::interrupted: return "interrupted";
  }
  return "?";
}

std::string GgOptions::invalid_reason() const {
  if (directions < 2 || directions > 100000) return "directions must be in [2, 100000]";
  return continuation.invalid_reason();
}

namespace {

void check_model(const Model& model, double speed, const GgOptions& options) {
  if (const std::string why = options.invalid_reason(); !why.empty()) throw OptionsError("GgOptions: " + why);
  if (!model.longitudinal()) {
    throw OptionsError("the g-g envelope needs the quasi-steady model (ModelOptions::longitudinal)");
  }
  if (!model.vehicle().has_brakes) {
    throw OptionsError("the g-g envelope brakes: the vehicle needs [brakes] front_share (the brake balance)");
  }
  if (!(std::isfinite(speed) && speed > 0.0 && speed <= model.range().max_speed)) {
    throw OptionsError("the g-g envelope's speed must be in (0, " + std::to_string(model.range().max_speed) + "] m/s");
  }
}

ContinuationOptions ray_options(const GgOptions& o) {
  ContinuationOptions c = o.continuation;
  c.ay_start = 0.0;
  c.ay_end.reset();
  c.stop_at_fold = true;
  c.locate_stability_changes = false;
  if (o.cancel) c.cancel = o.cancel;
  return c;
}

GgEnd end_of(StopReason r) {
  switch (r) {
    case StopReason::physical_limit: return GgEnd::physical_limit;
    case StopReason::beta_bound:
    case StopReason::delta_bound:
    case StopReason::xi_bound:
    case StopReason::speed_bound: return GgEnd::outside_range;
    case StopReason::interrupted: return GgEnd::interrupted;
    default: return GgEnd::not_converged;
  }
}

/// The limit of the ray from its curve: the first fold, else its last state.
GgPoint limit_of(const Curve& curve, double speed, double theta) {
  GgPoint p;
  p.speed = speed;
  p.theta = theta;
  const CurvePoint* at = nullptr;
  for (const CurvePoint& c : curve.points) {
    if (c.kind == PointKind::fold) {
      at = &c;
      p.end = GgEnd::fold;
      break;
    }
  }
  if (!at) {
    p.end = end_of(curve.stop);
    p.message = curve.stop_message;
    if (curve.points.empty()) return p;
    at = &curve.points.back();
  }
  p.state = at->state;
  p.ay = at->state.ay;
  p.ax = at->state.ax;
  p.r = std::hypot(p.ay, p.ax);
  return p;
}

}  // namespace

GgPoint gg_ray(const Model& model, double speed, double theta, const GgOptions& options) {
  check_model(model, speed, options);
  CurveTracer tracer(model, ray_options(options));
  return limit_of(tracer.trace(Manoeuvre::gg_ray(speed, theta)), speed, theta);
}

GgEnvelope gg_envelope(const Model& model, double speed, const GgOptions& options) {
  check_model(model, speed, options);
  CurveTracer tracer(model, ray_options(options));
  GgEnvelope e;
  e.speed = speed;
  e.points.reserve(static_cast<std::size_t>(options.directions));
  Curve curve;
  for (int k = 0; k < options.directions; ++k) {
    const double theta = 2.0 * kPi * k / options.directions;
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
      GgPoint p;
      p.speed = speed;
      p.theta = theta;
      p.end = GgEnd::interrupted;
      p.message = "interrupted";
      e.points.push_back(std::move(p));
      continue;
    }
    tracer.trace(Manoeuvre::gg_ray(speed, theta), curve);
    e.points.push_back(limit_of(curve, speed, theta));
  }
  return e;
}

GgMetrics gg_metrics(const GgEnvelope& e) {
  GgMetrics m;
  m.speed = e.speed;
  const std::size_t n = e.points.size();
  bool all = n >= 3;
  double area = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const GgPoint& a = e.points[k];
    const GgPoint& b = e.points[(k + 1) % n];
    if (!a.limit()) all = false;
    if (a.limit() && (!std::isfinite(m.ay_max) || a.ay > m.ay_max)) {
      m.ay_max = a.ay;
      m.ax_at_ay_max = a.ax;
    }
    area += a.ay * b.ax - b.ay * a.ax;  // the shoelace formula
  }
  if (all) m.area = 0.5 * std::abs(area);
  if (n % 2 == 0 && n > 0) {
    if (e.points[0].limit()) m.ax_traction = e.points[0].ax;
    if (e.points[n / 2].limit()) m.ax_braking = e.points[n / 2].ax;
  }
  return m;
}

}  // namespace cornering
