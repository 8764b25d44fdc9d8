#include "cornering/continuation/metrics.hpp"
#include "cornering/gg/gg.hpp"

#include "cornering/io/text.hpp"

#include "steady_state/solver_detail.hpp"

#include <cmath>
#include <vector>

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
    if (!p.state.stability_judged) break;  // a quasi-steady state (ax != 0): not an equilibrium
    if (!p.state.stable || p.kind == PointKind::stability) {
      m.ay_stability_loss = p.state.ay;
      break;
    }
  }
  // The quasi-steady model at constant speed: the traction and braking limits
  // in straight running at this speed (the g-g rays theta = 0 and pi).
  const Model& model = tracer.model();
  if (model.longitudinal() && curve.manoeuvre.kind == ManoeuvreKind::constant_speed && !curve.manoeuvre.is_ray() &&
      model.vehicle().has_brakes) {
    GgOptions o;
    o.continuation = tracer.options();
    const GgPoint traction = gg_ray(model, curve.manoeuvre.held, 0.0, o);
    const GgPoint braking = gg_ray(model, curve.manoeuvre.held, kPi, o);
    if (traction.limit()) m.ax_traction = traction.ax;
    if (braking.limit()) m.ax_braking = braking.ax;
  }
  if (!curve.points.empty() && curve.points.front().kind == PointKind::start && curve.points.front().state.ay == 0.0) {
    m.understeer_gradient_0 = curve.points.front().understeer_gradient;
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
      // At the limit itself (the request is the fold's ay, to the accuracy
      // the fold is located with) K is infinite: what the tangent gives
      // there is the noise of a vertical tangent, never a number to report.
      if (m.limit && m.limit_kind == "fold" && std::abs(at_ay[i] - m.limit->state.ay) <= 1e-9 * std::abs(m.limit->state.ay)) {
        a.point.understeer_gradient.reset();
        a.why = "ay = " + format_double(at_ay[i]) +
                " m/s^2 is the limit of this manoeuvre (a fold), where the understeer gradient is infinite";
      }
    }
    m.at.push_back(std::move(a));
  }
  return m;
}

CarSpeeds car_speeds(const Model& model) {
  CarSpeeds out;
  detail::NewtonSolver newton(model, Manoeuvre::constant_speed(1.0));
  struct Sample {
    double u = 0.0;
    bool solved = false;
    double gain = 0.0;  // r / delta at ay -> 0 [1/s]
    bool stable = false;
  };
  // Straight running at speed u: its stability and the gain u d rho / d delta
  // along the constant-speed curve there (from its exact tangent).
  auto at = [&](double u) {
    Sample s;
    s.u = u;
    newton.set_manoeuvre(Manoeuvre::constant_speed(u));
    const SolveResult r = newton.solve(0.0);
    CurveRates rates;
    if (!r.summary.converged() || !newton.rates(rates) || rates.delta == 0.0) return s;
    s.gain = u * rates.rho / rates.delta;
    s.stable = r.state.stable;
    s.solved = std::isfinite(s.gain);
    return s;
  };
  const double lo = 1.0, hi = model.range().max_speed;
  out.speed_low = lo;
  out.speed_high = hi;
  constexpr int kScan = 24;  // geometric: the gain's peak lies at some 15-30 m/s for road cars
  std::vector<Sample> scan;
  for (int i = 0; i < kScan; ++i) scan.push_back(at(lo * std::pow(hi / lo, i / (kScan - 1.0))));

  // The critical speed: the first sign change of `stable`, bisected.
  for (int i = 1; i < kScan; ++i) {
    if (!(scan[i - 1].solved && scan[i].solved)) break;
    if (scan[i - 1].stable && !scan[i].stable) {
      double a = scan[i - 1].u, b = scan[i].u;
      bool ok = true;
      while (b - a > 1e-10 * b) {
        const double c = 0.5 * (a + b);
        const Sample s = at(c);
        if (!s.solved) {
          ok = false;
          break;
        }
        (s.stable ? a : b) = c;
      }
      if (ok) out.critical = 0.5 * (a + b);
      break;
    }
    if (!scan[i - 1].stable) break;  // unstable from the lowest speed: no critical speed to name
  }

  // The characteristic speed: an interior maximum of the gain (positive, on
  // speeds that solve), refined by golden sections.
  int best = -1;
  for (int i = 0; i < kScan; ++i) {
    if (!scan[i].solved || !(scan[i].gain > 0.0)) break;  // past the critical speed of an oversteering car
    if (best < 0 || scan[i].gain > scan[best].gain) best = i;
  }
  if (best > 0 && best + 1 < kScan && scan[best + 1].solved && scan[best + 1].gain > 0.0) {
    const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = scan[best - 1].u, b = scan[best + 1].u;
    double c = b - phi * (b - a), d = a + phi * (b - a);
    Sample sc = at(c), sd = at(d);
    bool ok = sc.solved && sd.solved;
    while (ok && b - a > 1e-7) {
      if (sc.gain > sd.gain) {
        b = d;
        d = c;
        sd = sc;
        c = b - phi * (b - a);
        sc = at(c);
        ok = sc.solved;
      } else {
        a = c;
        c = d;
        sc = sd;
        d = a + phi * (b - a);
        sd = at(d);
        ok = sd.solved;
      }
    }
    if (ok) {
      const Sample peak = at(0.5 * (a + b));
      if (peak.solved) {
        out.characteristic = peak.u;
        out.yaw_rate_gain_peak = peak.gain;
      }
    }
  }
  return out;
}

}  // namespace cornering
