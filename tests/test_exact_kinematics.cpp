// Exact slips (docs/model.md section 11) and the tyre-property-file car: the
// exact equilibrium checked wheel by wheel with the public tyre evaluation,
// exact and linearised slips agreeing to first order, and the second bundled
// car followed through its fold on every manoeuvre and differential.
#include "support.hpp"

using namespace cornering;

namespace {

Vehicle sports_car() { return read_vehicle_file(test::data_file("vehicles/sports_rwd_mf61.toml")); }

Model model_of(const Vehicle& v, SlipKinematics k, Differential d) {
  ModelOptions o;
  o.kinematics = k;
  o.differential = d;
  return Model(v, o);
}

/// The tyre of one wheel as mounted: a right wheel is the mirror image of a
/// property file that describes a left one, Fy(alpha, gamma) -> -Fy(-alpha,
/// -gamma); the left wheel leans by -camber, the right by +camber.
std::pair<double, double> wheel_forces(const TyreSpec& t, bool right, double kappa, double alpha, double Fz, double Vx) {
  const bool file_right = t.kind == TyreKind::property_file && t.property->side == TyreSide::right;
  const double gamma = right ? t.camber : -t.camber;
  if (t.kind == TyreKind::property_file && right != file_right) {
    const TyreEvaluation e = evaluate_tyre(t, Fz, kappa, -alpha, -gamma, Vx);
    return {e.Fx, -e.Fy};
  }
  const TyreEvaluation e = evaluate_tyre(t, Fz, kappa, alpha, gamma, Vx);
  return {e.Fx, e.Fy};
}

/// The steady-state equations of section 2 without small angles, summed here
/// wheel by wheel from the reported state: residuals of the x, y forces [N]
/// and the yaw moment [N m].
std::array<double, 3> exact_residuals(const Vehicle& v, const SteadyState& s) {
  const double a1 = v.body.cg_to_front_axle, a2 = v.body.cg_to_rear_axle;
  const double h1 = v.front_axle.track / 2.0, h2 = v.rear_axle.track / 2.0;
  const double cd = std::cos(s.delta), sd = std::sin(s.delta);
  double X = 0.0, Y = 0.0, N = 0.0;
  for (int w = 0; w < 4; ++w) {
    const bool front = w < 2, right = w % 2 == 1;
    const double x = front ? a1 : -a2;
    const double y = right ? -(front ? h1 : h2) : (front ? h1 : h2);
    const double vx = s.u * (1.0 - s.rho * y), vy = s.u * (s.beta + s.rho * x);  // Vx = u - r y, Vy = v + r x
    const double Fz = front ? (right ? s.Fz12 : s.Fz11) : (right ? s.Fz22 : s.Fz21);
    double fx = 0.0, fy = 0.0;
    if (front) {
      const double vxw = vx * cd + vy * sd, vyw = -vx * sd + vy * cd;
      const auto [Fxw, Fyw] = wheel_forces(v.front_tyre, right, 0.0, std::atan(vyw / vxw), Fz, vxw);
      fx = Fxw * cd - Fyw * sd;
      fy = Fxw * sd + Fyw * cd;
    } else {
      const double spin = s.u * (1.0 + (right ? s.xi22 : s.xi21));  // omega R2
      const auto [Fxw, Fyw] = wheel_forces(v.rear_tyre, right, (spin - vx) / vx, std::atan(vy / vx), Fz, vx);
      fx = Fxw;
      fy = Fyw;
    }
    X += fx;
    Y += fy;
    N += x * fy - y * fx;
  }
  const double m = v.body.mass;
  return {X - v.body.drag_area * s.u * s.u / 2.0 + m * s.u * s.u * s.beta * s.rho, Y - m * s.u * s.u * s.rho, N};
}

}  // namespace

TEST_CASE("exact slips: every solved state balances the forces of its four wheels", "[exact_kinematics]") {
  for (const Vehicle& v : {reference_vehicle(), sports_car()}) {
    for (Differential d : {Differential::locked, Differential::open, Differential::limited_slip}) {
      Vehicle car = v;
      if (!car.has_limited_slip) {
        car.limited_slip = {0.0, 100.0, 2.0};
        car.has_limited_slip = true;
      }
      const Model model = model_of(car, SlipKinematics::exact, d);
      for (const Manoeuvre& man : {Manoeuvre::constant_speed(20.0), Manoeuvre::constant_steer(0.04),
                                   Manoeuvre::constant_radius(-50.0)}) {
        const Curve c = trace_curve(model, man);
        INFO(v.name << ", " << to_string(d) << ", " << to_string(man.kind) << " " << man.held << ": "
                    << c.stop_message);
        REQUIRE(c.points.size() > 20);
        const double scale = car.body.mass * car.gravity;
        for (std::size_t i = 0; i < c.points.size(); i += 3) {
          const SteadyState& s = c.points[i].state;
          if (s.u == 0.0) continue;
          INFO("ay = " << s.ay);
          const std::array<double, 3> r = exact_residuals(car, s);
          CHECK(std::abs(r[0]) < 1e-7 * scale);
          CHECK(std::abs(r[1]) < 1e-7 * scale);
          CHECK(std::abs(r[2]) < 1e-7 * scale * car.body.cg_to_front_axle);
        }
      }
    }
  }
}

TEST_CASE("exact and linearised slips agree to first order as the angles and slips go to zero",
          "[exact_kinematics]") {
  // At constant speed without drag every angle, slip and the curvature grow
  // with ay, so the two kinematics differ at second order: their relative
  // difference falls at least in proportion to ay (at least halves when ay
  // halves), and is small at small ay. (With drag the rear slips tend to the
  // drive slip, not to zero, and the relative gap to a floor of that order;
  // so it does on the sports car, whose MF 6.1 tyres have camber, offsets and
  // rolling resistance: slips that stay as ay -> 0. There only the bound holds.)
  for (Vehicle v : {reference_vehicle(), sports_car()}) {
    v.body.drag_area = 0.0;
    for (Differential d : {Differential::locked, Differential::open}) {
      SteadyStateSolver exact(model_of(v, SlipKinematics::exact, d), Manoeuvre::constant_speed(20.0));
      SteadyStateSolver linear(model_of(v, SlipKinematics::linear, d), Manoeuvre::constant_speed(20.0));
      std::vector<double> gap;
      for (double ay : {1.6, 0.8, 0.4, 0.2}) {
        const SolveResult e = exact.solve(ay), l = linear.solve(ay);
        REQUIRE(e.summary.converged());
        REQUIRE(l.summary.converged());
        const double steer = std::abs(e.state.delta - l.state.delta) / std::abs(l.state.delta);
        const double handling = std::abs(e.state.delta_minus_l_rho - l.state.delta_minus_l_rho) /
                                std::abs(l.state.delta) ;
        gap.push_back(std::max(steer, handling));
        INFO(v.name << ", " << to_string(d) << ", ay = " << ay << ": delta " << e.state.delta << " vs "
                    << l.state.delta << ", relative gap " << gap.back());
        CHECK(gap.back() < 0.02 * ay);  // 2 % per m/s^2
      }
      if (v.front_tyre.kind == TyreKind::property_file) continue;
      for (std::size_t i = 1; i < gap.size(); ++i) {
        INFO(v.name << ", " << to_string(d) << ": gaps " << gap[i - 1] << " -> " << gap[i]);
        CHECK(gap[i] / gap[i - 1] < 0.62);
        CHECK(gap[i] / gap[i - 1] > 0.1);  // and it is a real difference, not noise
      }
    }
  }
}

TEST_CASE("the second bundled car: exact slips through the fold on every manoeuvre and differential",
          "[exact_kinematics]") {
  const Vehicle v = sports_car();
  REQUIRE(v.front_tyre.kind == TyreKind::property_file);
  REQUIRE(v.rear_tyre.kind == TyreKind::property_file);
  CHECK(Model(v).exact_kinematics());  // the default for property-file tyres
  CHECK_FALSE(Model(reference_vehicle()).exact_kinematics());
  const double mu = peak_friction(v.rear_tyre, derive(v).Fz0_2);
  for (Differential d : {Differential::locked, Differential::open, Differential::limited_slip}) {
    ModelOptions o;
    o.differential = d;
    const Model model(v, o);
    for (const Manoeuvre& man : {Manoeuvre::constant_speed(20.0), Manoeuvre::constant_speed(35.0),
                                 Manoeuvre::constant_steer(radians_from_degrees(2.0)),
                                 Manoeuvre::constant_radius(35.0), Manoeuvre::constant_radius(-100.0)}) {
      const Curve c = trace_curve(model, man);
      INFO(to_string(d) << ", " << to_string(man.kind) << " " << man.held << ": " << c.stop_message);
      CHECK(c.complete());
      int folds = 0;
      double fold_ay = 0.0;
      for (const CurvePoint& p : c.points) {
        CHECK(test::residual_norm(model, p.state) <= 1e-9);
        if (p.kind == PointKind::fold && folds++ == 0) fold_ay = std::abs(p.state.ay);
      }
      CHECK(folds >= 1);
      // The limit is the tyres' grip: between 80 % and 105 % of mu g.
      CHECK(fold_ay > 0.8 * mu * v.gravity);
      CHECK(fold_ay < 1.05 * mu * v.gravity);
    }
  }
}

TEST_CASE("a point outside the property file's limits is flagged, not clipped", "[exact_kinematics]") {
  // Constant steer of 2 deg, locked: the slow, tight end of the curve spins
  // the inner rear wheel past KPUMAX = 1.5 of the file.
  ModelOptions o;
  o.differential = Differential::locked;
  const Model model(sports_car(), o);
  const Curve c = trace_curve(model, Manoeuvre::constant_steer(radians_from_degrees(2.0)));
  REQUIRE(c.complete());
  int flagged = 0;
  for (const CurvePoint& p : c.points) {
    const SteadyState& s = p.state;
    const double y = model.vehicle().rear_axle.track / 2.0;
    const double kappa21 = (1.0 + s.xi21 - (1.0 - s.rho * y)) / (1.0 - s.rho * y);  // the inner (left) rear wheel
    if (kappa21 > 1.5) {
      CHECK(s.tyre_limit == "KPUMAX@21");
      ++flagged;
    } else if (std::abs(s.alpha1) < 0.5 && kappa21 < 1.45) {
      CHECK(s.tyre_limit.empty());
    }
  }
  CHECK(flagged > 0);
  // The paper's tyres have no such limits.
  const Curve paper = trace_curve(Model(reference_vehicle()), Manoeuvre::constant_steer(radians_from_degrees(2.0)));
  for (const CurvePoint& p : paper.points) CHECK(p.state.tyre_limit.empty());
}
