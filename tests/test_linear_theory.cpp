// The linear-tyre theory of the paper's section 3 (docs/model.md section 6): closed
// forms checked on solved steady states.
#include "support.hpp"

using namespace cornering;

namespace {

const Vehicle& car() {
  static const Vehicle v = reference_vehicle();
  return v;
}

SolverOptions tight() {
  SolverOptions o;
  o.residual_tolerance = 1e-14;
  return o;
}

std::vector<Manoeuvre> manoeuvres() {
  return {Manoeuvre::constant_speed(10.0),        Manoeuvre::constant_speed(20.0),
          Manoeuvre::constant_speed(40.0),        Manoeuvre::constant_steer(2.0 * M_PI / 180.0),
          Manoeuvre::constant_steer(5.0 * M_PI / 180.0), Manoeuvre::constant_steer(10.0 * M_PI / 180.0),
          Manoeuvre::constant_radius(20.0),       Manoeuvre::constant_radius(60.0)};
}

SteadyState solved(const Model& model, const Manoeuvre& m, double ay, const SolverOptions& o = tight()) {
  SteadyStateSolver solver(model, m, o);
  const SolveResult r = solver.solve(ay);
  INFO(r.summary.message);
  REQUIRE(r.summary.converged());
  return r.state;
}

}  // namespace

TEST_CASE("Reference car coefficients, eqs. (17), (25), (32), (33)", "[coeffs]") {
  const DerivedQuantities q = derive(car());
  // The paper's three numbers, to 3 significant digits.
  CHECK(q.K0 == Approx(0.00333).epsilon(5e-4));
  CHECK(q.G == Approx(-0.0163).epsilon(5e-4));
  CHECK(q.F == Approx(0.519).epsilon(5e-4));
  // The vehicle file's comments: K0 = 0.003330, G = -0.016296, F = 0.51901.
  CHECK(q.K0 == Approx(0.003330).epsilon(2e-4));
  CHECK(q.G == Approx(-0.016296).epsilon(5e-5));
  CHECK(q.F == Approx(0.51901).epsilon(2e-5));
  // C1 = 39644 N/rad, C2 = 58219 N/rad, k1 = 2.7777 /rad, k2 = 6.4841 /rad,
  // B1 = 0.208982 /m, B2 = 0.170328 /m.
  CHECK(q.C1 == Approx(39644).epsilon(2e-5));
  CHECK(q.C2 == Approx(58219).epsilon(2e-5));
  CHECK(q.k1 == Approx(2.7777).epsilon(5e-5));
  CHECK(q.k2 == Approx(6.4841).epsilon(5e-5));
  CHECK(q.B1 == Approx(0.208982).epsilon(5e-6));
  CHECK(q.B2 == Approx(0.170328).epsilon(5e-6));
  // 1.87 deg/g
  CHECK(q.K0 * car().gravity * 180.0 / M_PI == Approx(1.87).epsilon(3e-3));
  // F = (C1 + C2) t2^2 / (4 l C1), the second form of eq. (32).
  const double t2 = car().rear_axle.track;
  CHECK(q.F == Approx((q.C1 + q.C2) * t2 * t2 / (4.0 * q.l * q.C1)).epsilon(1e-14));
}

TEST_CASE("cornering coeffs prints the derived quantities", "[coeffs][cli]") {
  const test::CliResult r = test::run_cli({"coeffs"});
  REQUIRE(r.exit_code == 0);
  const DerivedQuantities q = derive(car());
  const std::pair<const char*, double> expected[] = {{"K0", q.K0}, {"G", q.G},   {"F", q.F},   {"C1", q.C1},
                                                     {"C2", q.C2}, {"k1", q.k1}, {"k2", q.k2}, {"B1", q.B1},
                                                     {"B2", q.B2}, {"A", q.A},   {"Cc", q.Cc}, {"G_eff", q.G},
                                                     {"F_eff", q.F}};
  std::istringstream lines(r.out);
  std::string line;
  int i = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("differential: locked (", 0) == 0) break;  // the last line
    std::istringstream fields(line);
    std::string name;
    double value = 0.0;
    fields >> name >> value;
    REQUIRE(i < 13);
    CHECK(name == expected[i].first);
    CHECK(value == Approx(expected[i].second).epsilon(1e-5));
    ++i;
  }
  CHECK(i == 13);
  CHECK(line.find("differential: locked (") == 0);
}

TEST_CASE("linear-first-order: eqs. (28), (30), (31) hold on solved points", "[linear]") {
  const Model model(car(), {TyreModel::linear_first_order});
  const DerivedQuantities& q = model.derived();
  const double m = car().body.mass;
  const double a1 = car().body.cg_to_front_axle;
  const double a2 = car().body.cg_to_rear_axle;
  for (const Manoeuvre& man : manoeuvres()) {
    for (double ay : {0.0, 0.5, 2.0, 4.0, 6.0}) {
      const SteadyState s = solved(model, man, ay);
      INFO(to_string(man.kind) << " " << man.held << ", ay = " << ay);
      const double xi = s.xi21;
      CHECK(s.xi21 == s.xi22);
      // eq. (31): delta - l rho = alpha1 - alpha2 = (K0 + G xi + F / u^2) ay
      const double lhs = s.delta - q.l * s.rho;
      CHECK(test::close(lhs, s.alpha1 - s.alpha2, 1e-12, 1e-6));
      CHECK(test::close(lhs, handling_eq31(q, ay, s.rho, xi), 1e-12, 1e-6));
      // eq. (30)
      CHECK(test::close(s.alpha1, (m * a2 * ay - s.Mz2) / (2.0 * q.l * q.C1), 1e-12, 1e-6));
      CHECK(test::close(s.alpha2, (m * a1 * ay + s.Mz2) / (2.0 * q.l * q.C2), 1e-12, 1e-6));
      // eq. (28)
      const double xi28 = (-m * s.u * s.u * s.beta * s.rho + q.Cc * s.rho * ay + 2.0 * q.C1 * s.alpha1 * s.delta +
                           car().body.drag_area * s.u * s.u / 2.0) /
                          (2.0 * q.C2);
      CHECK(test::close(xi, xi28, 1e-12, 1e-5));
      // eq. (25)
      CHECK(test::close(s.Mz2, -q.A * s.rho + q.Cc * xi * ay, 1e-12, 1.0));
    }
  }
}

TEST_CASE("linear: the rear forces are the exact solution (20)-(23)", "[linear]") {
  const Model model(car(), {TyreModel::linear});
  const DerivedQuantities& q = model.derived();
  const double d2 = car().rear_axle.roll_centre_height;
  const double t2 = car().rear_axle.track;
  const double m = car().body.mass;
  for (const Manoeuvre& man : manoeuvres()) {
    for (double ay : {0.0, 2.0, 6.0}) {
      const SteadyState s = solved(model, man, ay);
      INFO(to_string(man.kind) << " " << man.held << ", ay = " << ay);
      const double xi = s.xi21;
      // Solving the 2x2 system (20) by hand: with Delta = Fx22 - Fx21,
      // Mz2 = (-A rho + Cc xi ay) / (1 - xi k2 d2 / l) and
      // Fx2 = 2 C2 xi - rho t2 k2 (m B2 ay + d2 Delta / (2 l)).
      const double Mz2 = (-q.A * s.rho + q.Cc * xi * ay) / (1.0 - xi * q.k2 * d2 / q.l);
      const double Delta = 2.0 * Mz2 / t2;
      const double Fx2 = 2.0 * q.C2 * xi - s.rho * t2 * q.k2 * (m * q.B2 * ay + d2 * Delta / (2.0 * q.l));
      CHECK(test::close(s.Mz2, Mz2, 1e-11, 1.0));
      CHECK(test::close(s.Fx21 + s.Fx22, Fx2, 1e-11, 1.0));
      CHECK(test::close(s.Fy1, 2.0 * q.C1 * s.alpha1, 1e-12, 1.0));  // eq. (19)
      CHECK(test::close(s.Fy2, 2.0 * q.C2 * s.alpha2, 1e-12, 1.0));
    }
  }
}

TEST_CASE("linear and linear-first-order agree to first order", "[linear]") {
  // The first-order model drops the Mz2 terms of the rear load transfer in the
  // rear forces: terms of order xi Mz2 and rho Mz2. At constant radius and
  // ay -> 0, Mz2 ~ -A rho and xi ~ rho^2, so the relative difference in
  // delta - l rho must fall like rho^2 (by ~4 each time R doubles).
  const Model exact(car(), {TyreModel::linear});
  const Model first(car(), {TyreModel::linear_first_order});
  double previous = 0.0;
  for (double R : {10.0, 20.0, 40.0, 80.0, 160.0}) {
    const Manoeuvre man = Manoeuvre::constant_radius(R);
    const SteadyState a = solved(exact, man, 0.0);
    const SteadyState b = solved(first, man, 0.0);
    const double ha = a.delta_minus_l_rho;
    const double hb = b.delta_minus_l_rho;
    const double relative = std::abs(ha - hb) / std::abs(ha);
    INFO("R = " << R << ": relative difference " << relative);
    CHECK(relative < 1e-2);
    if (previous > 0.0) CHECK(previous / relative > 3.5);
    previous = relative;
  }
  // Without the coupling the two models are the same model.
  ModelOptions o{TyreModel::linear};
  o.mz2_load_coupling = false;
  const Model uncoupled(car(), o);
  for (const Manoeuvre& man : manoeuvres()) {
    const SteadyState a = solved(uncoupled, man, 3.0);
    const SteadyState b = solved(first, man, 3.0);
    CHECK(test::close(a.delta, b.delta, 1e-11, 1e-3));
    CHECK(test::close(a.Mz2, b.Mz2, 1e-11, 1.0));
    CHECK(test::close(a.xi21, b.xi21, 1e-11, 1e-4));
  }
}

TEST_CASE("Open differential, linear tyres: delta - l rho = K0 ay on every manoeuvre", "[linear][open]") {
  for (TyreModel t : {TyreModel::linear, TyreModel::linear_first_order}) {
    ModelOptions o{t};
    o.differential = Differential::open;
    const Model model(car(), o);
    const double K0 = model.derived().K0;
    for (const Manoeuvre& man : manoeuvres()) {
      for (double ay : {0.0, 1.0, 3.0, 6.0}) {
        const SteadyState s = solved(model, man, ay);
        INFO(to_string(t) << " " << to_string(man.kind) << " " << man.held << ", ay = " << ay);
        CHECK(std::abs(s.Mz2) < 1e-8);
        CHECK(std::abs(s.Fx21 - s.Fx22) < 1e-8);
        CHECK(std::abs(s.delta_minus_l_rho - K0 * ay) <= 1e-12 * std::max(K0 * ay, 1e-3));
      }
    }
  }
}

TEST_CASE("Limits as ay -> 0: eqs. (36), (40), (43) and the signs of (44)", "[linear][limits]") {
  const Model first(car(), {TyreModel::linear_first_order});
  const DerivedQuantities& q = first.derived();
  for (double u : {10.0, 25.0, 40.0}) {  // (36): alpha1 - alpha2 -> 0 at constant speed
    const SteadyState s0 = solved(first, Manoeuvre::constant_speed(u), 0.0);
    CHECK(std::abs(s0.alpha1 - s0.alpha2) < 1e-15);
    const SteadyState s = solved(first, Manoeuvre::constant_speed(u), 1e-3);
    CHECK(std::abs(s.alpha1 - s.alpha2) < 1e-5);
  }
  for (double deg : {2.0, 5.0, 10.0}) {  // (40): delta - l rho -> F delta / (F + l)
    const double delta = deg * M_PI / 180.0;
    const SteadyState s = solved(first, Manoeuvre::constant_steer(delta), 0.0);
    CHECK(test::close(s.delta_minus_l_rho, q.F * delta / (q.F + q.l), 1e-12));
  }
  for (double R : {20.0, 35.0, 100.0}) {  // (43): delta - l rho -> F / R
    const SteadyState s = solved(first, Manoeuvre::constant_radius(R), 0.0);
    CHECK(test::close(s.delta_minus_l_rho, q.F / R, 1e-12));
  }
  // (44): at ay -> 0 on a finite radius, Fy1 = -Mz2 / l > 0, Fy2 = Mz2 / l < 0,
  // for every tyre model; |Mz2| grows as the radius shrinks.
  for (TyreModel t : {TyreModel::magic_formula, TyreModel::linear, TyreModel::linear_first_order}) {
    const Model model(car(), {t});
    double previous = 0.0;
    for (double R : {200.0, 60.0, 35.0, 20.0}) {
      const SteadyState s = solved(model, Manoeuvre::constant_radius(R), 0.0);
      INFO(to_string(t) << ", R = " << R);
      CHECK(s.Mz2 < 0.0);
      CHECK(s.Fy1 > 0.0);
      CHECK(s.Fy2 < 0.0);
      CHECK(test::close(s.Fy1, -s.Mz2 / q.l, 1e-10));
      CHECK(test::close(s.Fy2, s.Mz2 / q.l, 1e-10));
      CHECK(-s.Mz2 > previous);
      previous = -s.Mz2;
    }
    previous = 0.0;
    for (double deg : {1.0, 3.0, 5.0, 10.0}) {
      const SteadyState s = solved(model, Manoeuvre::constant_steer(deg * M_PI / 180.0), 0.0);
      INFO(to_string(t) << ", delta = " << deg << " deg");
      CHECK(s.Mz2 < 0.0);
      CHECK(s.Fy1 > 0.0);
      CHECK(s.Fy2 < 0.0);
      CHECK(-s.Mz2 > previous);
      previous = -s.Mz2;
    }
  }
}
