// Statements of the paper (docs/model.md section 8), checked on the solved model.
#include "support.hpp"

#include <set>

using namespace cornering;

namespace {

const Vehicle& car() {
  static const Vehicle v = reference_vehicle();
  return v;
}

SteadyState solved(const Model& model, const Manoeuvre& m, double ay) {
  SteadyStateSolver solver(model, m);
  const SolveResult r = solver.solve(ay);
  INFO(r.summary.message);
  REQUIRE(r.summary.converged());
  return r.state;
}

/// Relative difference of delta - l rho between Magic Formula and linear tyres.
double mf_vs_linear(const Manoeuvre& man, double ay) {
  const Model mf(car(), {TyreModel::magic_formula});
  const Model lin(car(), {TyreModel::linear});
  const double a = solved(mf, man, ay).delta_minus_l_rho;
  const double b = solved(lin, man, ay).delta_minus_l_rho;
  return std::abs(a - b) / std::abs(b);
}

}  // namespace

TEST_CASE("Constant speed, linear tyres: xi < 0.012 for ay <= 6 m/s^2, 10 <= u <= 40 m/s (figure 3)", "[paper]") {
  const Model model(car(), {TyreModel::linear});
  double largest = 0.0;
  for (double u = 10.0; u <= 40.0; u += 2.5) {
    SteadyStateSolver solver(model, Manoeuvre::constant_speed(u));
    for (double ay = 0.0; ay <= 6.0 + 1e-12; ay += 0.25) {
      const SolveResult r = solver.solve(ay);
      REQUIRE(r.summary.converged());
      largest = std::max({largest, r.state.xi21, r.state.xi22});
    }
  }
  INFO("largest xi: " << largest);
  CHECK(largest < 0.012);
  CHECK(largest > 0.008);  // the bound is nearly reached (u = 40 m/s, ay = 6 m/s^2)
}

TEST_CASE("Constant speed: xi at ay -> 0 is the drag-only value rhoSCx u^2 / (4 C2)", "[paper]") {
  const double C2 = derive(car()).C2;
  for (double u : {10.0, 20.0, 40.0}) {
    const double drag_only = car().body.drag_area * u * u / (4.0 * C2);
    const SteadyState lin = solved(Model(car(), {TyreModel::linear}), Manoeuvre::constant_speed(u), 0.0);
    CHECK(lin.xi21 == Approx(drag_only).epsilon(1e-12));
    CHECK(lin.xi21 > 0.0);
    // The Magic Formula tyre is a little softer at that slip.
    const SteadyState mf = solved(Model(car(), {TyreModel::magic_formula}), Manoeuvre::constant_speed(u), 0.0);
    CHECK(mf.xi21 == Approx(drag_only).epsilon(1e-2));
    CHECK(mf.xi21 >= lin.xi21);
  }
}

TEST_CASE("Linear tyres are adequate at small ay only for delta < 5 deg or R > 35 m (figures 7, 9)", "[paper]") {
  // At ay -> 0 the relative gap in delta - l rho between linear and Magic
  // Formula tyres: a few percent at most up to the thresholds, more beyond.
  // (l + F) / delta = 34.6 m at 5 deg: both thresholds are the same one.
  for (double R : {35.0, 60.0, 100.0}) {
    INFO("R = " << R);
    CHECK(mf_vs_linear(Manoeuvre::constant_radius(R), 0.0) < 0.03);
  }
  for (double deg : {1.0, 2.0, 5.0}) {
    INFO("delta = " << deg << " deg");
    CHECK(mf_vs_linear(Manoeuvre::constant_steer(deg * M_PI / 180.0), 0.0) < 0.03);
  }
  CHECK(mf_vs_linear(Manoeuvre::constant_radius(20.0), 0.0) > 0.05);
  CHECK(mf_vs_linear(Manoeuvre::constant_radius(10.0), 0.0) > 0.15);
  CHECK(mf_vs_linear(Manoeuvre::constant_steer(10.0 * M_PI / 180.0), 0.0) > 0.05);
  // And the gap grows steadily as the radius shrinks.
  double previous = 0.0;
  for (double R : {200.0, 100.0, 60.0, 35.0, 20.0, 10.0}) {
    const double gap = mf_vs_linear(Manoeuvre::constant_radius(R), 0.0);
    CHECK(gap > previous);
    previous = gap;
  }
}

TEST_CASE("Constant speed: linear and Magic Formula curves share the slope at ay -> 0", "[paper]") {
  for (double u : {10.0, 20.0, 40.0}) {
    const double gap = mf_vs_linear(Manoeuvre::constant_speed(u), 0.05);
    INFO("u = " << u << ": " << gap);
    // The rear tyres already carry the drag (xi = 0.0054 at 40 m/s), which
    // softens the Magic Formula ones a little: 0.5 % at 40 m/s.
    CHECK(gap < 1e-2);
  }
}

TEST_CASE("Dropping the Mz2 terms of the load transfer changes the results very little", "[paper]") {
  ModelOptions simple;
  simple.mz2_load_coupling = false;
  const Model full(car()), simpler(car(), simple);
  for (const Manoeuvre& man : {Manoeuvre::constant_speed(20.0), Manoeuvre::constant_steer(5.0 * M_PI / 180.0),
                               Manoeuvre::constant_radius(30.0)}) {
    for (double ay : {0.0, 2.0, 5.0, 7.0}) {
      const SteadyState a = solved(full, man, ay);
      const SteadyState b = solved(simpler, man, ay);
      INFO(to_string(man.kind) << ", ay = " << ay);
      // The motion hardly changes (delta within 1 %, beta within 0.06 deg); the handling-diagram
      // ordinate and Mz2 within a few percent (2.5 % and 3.4 % at R = 30 m, ay = 6).
      CHECK(test::close(a.delta, b.delta, 0.01, 1e-3));
      CHECK(std::abs(a.beta - b.beta) < 1e-3);  // rad, 0.06 deg
      CHECK(test::close(a.delta_minus_l_rho, b.delta_minus_l_rho, 0.03, 1e-3));
      CHECK(test::close(a.Mz2, b.Mz2, 0.04, 50.0));
      if (std::abs(a.Mz2) > 1.0) CHECK(a.Fz21 != b.Fz21);  // but the coupling is really there
    }
  }
}

TEST_CASE("paper takes the common model options: another car's figures, --tyre refused", "[paper][cli]") {
  test::TempDir dir;
  const std::string sports = test::data_file("vehicles/sports_rwd_mf61.toml");
  const test::CliResult r = test::run_cli({"paper", "-o", dir.path().string(), "--vehicle", sports, "--differential",
                                           "open"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const test::Csv fig6 = test::parse_csv(test::read_file(dir.file("fig6_handling_constant_speed_linear_vs_mf.csv")));
  REQUIRE_FALSE(fig6.rows.empty());
  std::set<std::string> tyres;
  for (const auto& row : fig6.rows) {
    CHECK(row[fig6.column("vehicle")] == "sports-rwd-mf61");
    CHECK(row[fig6.column("differential")] == "open");
    tyres.insert(row[fig6.column("tyre")]);
  }
  CHECK(tyres == std::set<std::string>{"linear", "magic-formula pacejka_book_mf61.tir"});
  // The open differential: no yaw moment from the rear axle anywhere.
  for (std::size_t i = 0; i < fig6.rows.size(); ++i) CHECK(std::abs(fig6.number(i, "Mz2")) < 1e-6);

  const test::CliResult tyre = test::run_cli({"paper", "-o", dir.path().string(), "--tyre", "linear"});
  CHECK(tyre.exit_code == 2);
  CHECK(tyre.err.find("--tyre: paper draws every figure with its own tyres") != std::string::npos);
}
