#include "cornering/metrics.hpp"

#include <cmath>

namespace cornering {

CurveMetrics curve_metrics(CurveTracer& tracer, const Curve& curve, const std::vector<double>& at_ay) {
  CurveMetrics m;
  m.manoeuvre = curve.manoeuvre;
  m.stop = curve.stop;
  m.stop_message = curve.stop_message;
  m.complete = curve.complete();
  for (const CurvePoint& p : curve.points) {
    if (p.kind == PointKind::fold) {
      m.limit = p;
      m.limit_kind = "fold";
      break;
    }
  }
  if (!m.limit && curve.stop == StopReason::physical_limit && !curve.points.empty()) {
    m.limit = curve.points.back();
    m.limit_kind = "physical limit";
  }
  for (const CurvePoint& p : curve.points) {
    if (!p.state.stable || p.kind == PointKind::stability) {
      m.ay_stability_loss = p.state.ay;
      break;
    }
  }
  if (!curve.points.empty() && curve.points.front().kind == PointKind::start && curve.points.front().state.ay == 0.0) {
    m.understeer_gradient_0 = curve.points.front().understeer_gradient;
  }
  const double l = tracer.model().derived().l;
  if (m.understeer_gradient_0 && *m.understeer_gradient_0 != 0.0 &&
      curve.manoeuvre.kind == ManoeuvreKind::constant_speed) {
    const double K = *m.understeer_gradient_0;
    // The classical characteristic (understeer) or critical (oversteer) speed.
    (K > 0.0 ? m.characteristic_speed : m.critical_speed) = std::sqrt(l / std::abs(K));
  }
  if (at_ay.empty()) return m;
  std::vector<CurvePoint> points;
  const std::vector<SolveResult> answers = tracer.solve_on_branch(curve.manoeuvre, at_ay, &points);
  for (std::size_t i = 0; i < at_ay.size(); ++i) {
    MetricsAtAy a;
    a.ay = at_ay[i];
    a.solved = answers[i].summary.converged() && points[i].understeer_gradient.has_value();
    if (!a.solved) {
      a.why = answers[i].summary.converged() ? "no tangent at the point" : answers[i].summary.message;
    } else {
      a.point = points[i];
      const SteadyState& s = a.point.state;
      if (s.delta != 0.0) a.yaw_rate_gain = s.u * s.rho / s.delta;
      if (s.ay != 0.0) a.sideslip_gain = s.beta / s.ay;
    }
    m.at.push_back(std::move(a));
  }
  return m;
}

}  // namespace cornering
