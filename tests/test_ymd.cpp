// The yaw moment diagram (ymd.hpp, docs/model.md section 15): its trim points
// against the constant-speed steady states, straight running and mirror
// symmetry, the exact moment derivatives against central differences, the
// closed form of the linear single-track theory, every node's balance
// re-evaluated from scratch, every differential and both slip kinematics,
// and the command.
#include "support.hpp"

#include "cornering/ymd/ymd.hpp"

#include <map>

using namespace cornering;

namespace {

YmdGrid grid(double u, std::vector<double> beta_deg, std::vector<double> delta_deg) {
  YmdGrid g;
  g.speed = u;
  for (double b : beta_deg) g.beta.push_back(radians_from_degrees(b));
  for (double d : delta_deg) g.delta.push_back(radians_from_degrees(d));
  return g;
}

std::vector<double> range(double a, double b, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(a + (b - a) * k / (n - 1));
  return v;
}

Vehicle sports_car() { return read_vehicle_file(test::data_file("vehicles/sports_rwd_mf61.toml")); }

/// The node of a diagram at (i, j).
const YmdPoint& node(const YawMomentDiagram& d, std::size_t i, std::size_t j) {
  return d.nodes.at(j * d.grid.beta.size() + i);
}

/// Every solved row balances all but yaw to 1e-9 m g, re-evaluated from its
/// state alone, and its yaw residual is its N; returns how many rows solved.
int check_balance(const Model& model, const YawMomentDiagram& d) {
  const double mgl = model.vehicle().body.mass * model.vehicle().gravity * model.derived().l;
  int solved = 0;
  auto check = [&](const YmdPoint& p) {
    if (p.status != YmdStatus::solved) return;
    ++solved;
    INFO("beta = " << p.beta << ", delta = " << p.delta << ", kind " << to_string(p.kind));
    const std::vector<double> F = test::residuals(model, p.state);
    REQUIRE(F.size() >= 4);
    for (std::size_t k = 0; k < F.size(); ++k) {
      if (k != 2) CHECK(std::abs(F[k]) < 1e-9);
    }
    CHECK(std::abs(F[2] * mgl - p.N) <= 1e-9 * mgl);
    CHECK(p.Cn == Approx(p.N / mgl).margin(1e-15));
    CHECK(p.state.beta == p.beta);
    CHECK(p.state.delta == p.delta);
    CHECK(p.state.ay == Approx(p.state.u * p.state.u * p.state.rho).epsilon(1e-13));
  };
  for (const YmdPoint& p : d.nodes) check(p);
  for (const YmdPoint& p : d.trim) check(p);
  return solved;
}

}  // namespace

TEST_CASE("ymd: a trim point is the constant-speed steady state at its steer angle", "[ymd]") {
  for (Differential diff : {Differential::locked, Differential::open, Differential::limited_slip}) {
    const Model model(reference_vehicle(), {TyreModel::magic_formula, diff});
    for (double u : {15.0, 30.0}) {
      const YawMomentDiagram d = make_ymd(model, grid(u, range(-8, 8, 9), {-5, -3, -1, 0.5, 2, 4}));
      CHECK(check_balance(model, d) > 40);
      CurveTracer tracer(model);
      std::map<int, const YmdPoint*> principal;  // per line, the trim nearest beta = 0
      for (const YmdPoint& t : d.trim) {
        REQUIRE(t.kind == YmdPointKind::trim);
        CHECK(std::abs(t.Cn) <= 1e-10);
        const YmdPoint*& p = principal[t.j];
        if (!p || std::abs(t.beta) < std::abs(p->beta)) p = &t;
      }
      // Every line whose steer angle has a steady state on the principal
      // branch within the grid's sideslips trims there, at that state.
      int matched = 0;
      for (std::size_t j = 0; j < d.grid.delta.size(); ++j) {
        const double delta = d.grid.delta[j];
        INFO(to_string(diff) << ", u = " << u << ", delta = " << delta);
        const std::vector<SolveResult> r =
            tracer.solve_on_branch(Manoeuvre::constant_speed(u), BranchParameter::steer, {delta});
        if (!r.front().summary.converged() || std::abs(r.front().state.beta) > d.grid.beta.back()) {
          CHECK(principal.count(static_cast<int>(j)) == 0);  // beyond the car's limit at this speed
          continue;
        }
        REQUIRE(principal.count(static_cast<int>(j)) == 1);
        const YmdPoint* t = principal[static_cast<int>(j)];
        CHECK(std::abs(r.front().state.ay - t->state.ay) <= 1e-9);
        CHECK(std::abs(r.front().state.beta - t->beta) <= 1e-9);
        CHECK(std::abs(r.front().state.Mz2 - t->state.Mz2) <= 1e-6);
        CHECK(r.front().state.clutch == t->state.clutch);
        ++matched;
      }
      CHECK(matched >= 4);
    }
  }
}

TEST_CASE("ymd: straight running at the origin, and mirror symmetry", "[ymd]") {
  for (const Vehicle& v : {reference_vehicle(), sports_car()}) {
    for (Differential diff : {Differential::locked, Differential::open, Differential::limited_slip}) {
      Vehicle car = v;
      if (diff == Differential::limited_slip && !car.has_limited_slip) car = reference_vehicle();
      const Model model(car, {TyreModel::magic_formula, diff});
      INFO(to_string(diff) << (model.exact_kinematics() ? ", exact kinematics" : ", linear kinematics"));
      const YawMomentDiagram d = make_ymd(model, grid(25.0, range(-6, 6, 7), range(-4, 4, 5)));
      CHECK(check_balance(model, d) >= 30);
      const YmdPoint& o = node(d, 3, 2);
      REQUIRE(o.status == YmdStatus::solved);
      const double mgl = car.body.mass * car.gravity * model.derived().l;
      // A tyre property file's offsets (its small side force at zero slip)
      // leave straight running a trace of ay and N; the paper's tyres none.
      const double tol = model.exact_kinematics() ? 2e-2 : 1e-12;
      CHECK(std::abs(o.state.ay) <= tol);
      CHECK(std::abs(o.N) <= tol * mgl);
      CHECK(o.state.u == 25.0);
      CHECK(d.straight.status == YmdStatus::solved);
      CHECK(d.straight.N == Approx(o.N).margin(1e-9 * mgl));
      if (model.exact_kinematics()) continue;  // (a .tir tyre need not be symmetric)
      for (std::size_t j = 0; j < 5; ++j) {
        for (std::size_t i = 0; i < 7; ++i) {
          const YmdPoint& a = node(d, i, j);
          const YmdPoint& b = node(d, 6 - i, 4 - j);
          REQUIRE(a.status == b.status);
          if (a.status != YmdStatus::solved) continue;
          CHECK(a.state.ay == Approx(-b.state.ay).margin(1e-9));
          CHECK(a.N == Approx(-b.N).margin(1e-9 * mgl));
          CHECK(a.state.Mz2 == Approx(-b.state.Mz2).margin(1e-6));
          CHECK(a.dN_dbeta == Approx(b.dN_dbeta).epsilon(1e-8));
        }
      }
    }
  }
}

TEST_CASE("ymd: dN/dbeta and dN/ddelta are the central differences of neighbouring nodes", "[ymd]") {
  for (const Vehicle& v : {reference_vehicle(), sports_car()}) {
    for (Differential diff : {Differential::locked, Differential::open}) {
      const Model model(v, {TyreModel::magic_formula, diff});
      const double h = 1e-5;  // [deg]
      for (const auto& [b, dl] : std::vector<std::pair<double, double>>{{-3.0, 2.0}, {1.5, -1.0}, {-1.0, 4.5}}) {
        INFO(to_string(diff) << ": beta = " << b << " deg, delta = " << dl << " deg");
        const YawMomentDiagram d = make_ymd(model, grid(22.0, {b - h, b, b + h}, {dl - h, dl, dl + h}));
        const YmdPoint& c = node(d, 1, 1);
        REQUIRE(c.status == YmdStatus::solved);
        const double step = radians_from_degrees(2 * h);
        const double dN_dbeta = (node(d, 2, 1).N - node(d, 0, 1).N) / step;
        const double dN_ddelta = (node(d, 1, 2).N - node(d, 1, 0).N) / step;
        CHECK(c.dN_dbeta == Approx(dN_dbeta).epsilon(1e-6));
        CHECK(c.dN_ddelta == Approx(dN_ddelta).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("ymd: an open car with linear tyres is the linear single-track theory", "[ymd][linear]") {
  // With Fy1 = 2 C1 alpha1, Fy2 = 2 C2 alpha2 and Mz2 = 0 (an open axle:
  // equal torques, Fx21 = Fx22), alpha1 = delta - beta - a1 rho, alpha2 =
  // -beta + a2 rho, rho = ay / u^2, the lateral balance m ay = Fy1 + Fy2
  // gives ay = (2 C1 (delta - beta) - 2 C2 beta) / (m + (2 C1 a1 - 2 C2 a2) / u^2),
  // and N = 2 C1 a1 alpha1 - 2 C2 a2 alpha2; dN/dbeta and dN/ddelta follow.
  Vehicle v = reference_vehicle();
  v.differential = Differential::open;
  const Model model(v, {TyreModel::linear_first_order});
  const DerivedQuantities& q = model.derived();
  const double m = v.body.mass, a1 = v.body.cg_to_front_axle, a2 = v.body.cg_to_rear_axle;
  const double C1 = 2 * q.C1, C2 = 2 * q.C2;
  for (double u : {10.0, 30.0}) {
    const YawMomentDiagram d = make_ymd(model, grid(u, range(-1.2, 1.2, 7), range(-0.8, 0.8, 5)));
    const double den = m + (C1 * a1 - C2 * a2) / (u * u);
    int solved = 0;
    for (const YmdPoint& p : d.nodes) {
      INFO("u = " << u << ", beta = " << p.beta << ", delta = " << p.delta << ": " << p.message);
      REQUIRE(p.status == YmdStatus::solved);
      ++solved;
      const double ay = (C1 * (p.delta - p.beta) - C2 * p.beta) / den;
      const double rho = ay / (u * u);
      const double N = C1 * a1 * (p.delta - p.beta - a1 * rho) - C2 * a2 * (-p.beta + a2 * rho);
      const double drho_dbeta = -(C1 + C2) / den / (u * u), drho_ddelta = C1 / den / (u * u);
      const double dN_dbeta = C1 * a1 * (-1 - a1 * drho_dbeta) - C2 * a2 * (-1 + a2 * drho_dbeta);
      const double dN_ddelta = C1 * a1 * (1 - a1 * drho_ddelta) - C2 * a2 * a2 * drho_ddelta;
      const double scale = m * v.gravity * q.l;
      CHECK(std::abs(p.state.ay - ay) <= 1e-9 * v.gravity);
      CHECK(std::abs(p.N - N) <= 1e-9 * scale);
      CHECK(std::abs(p.state.Mz2) <= 1e-9 * scale);
      CHECK(p.dN_dbeta == Approx(dN_dbeta).epsilon(1e-9));
      CHECK(p.dN_ddelta == Approx(dN_ddelta).epsilon(1e-9));
    }
    CHECK(solved == 35);
    CHECK(check_balance(model, d) == 35 + static_cast<int>(d.trim.size()));
  }
}

TEST_CASE("ymd: nodes past a fold or a limit say why, and none is reported past them", "[ymd]") {
  // The open axle at 30 m/s cannot drive the car at large sideslip: its
  // constant-steer lines fold where the rear longitudinal force peaks.
  const Model model(reference_vehicle(), {TyreModel::magic_formula, Differential::open});
  const YawMomentDiagram d = make_ymd(model, grid(30.0, range(-15, 15, 31), range(-10, 10, 5)));
  int beyond = 0;
  for (std::size_t j = 0; j < d.grid.delta.size(); ++j) {
    for (int side : {1, -1}) {
      bool ended = false;
      for (int k = 0; k <= 15; ++k) {
        const YmdPoint& p = node(d, static_cast<std::size_t>(15 + side * k), j);
        if (p.status != YmdStatus::solved) {
          CHECK(!p.message.empty());
          ended = true;
          if (p.status == YmdStatus::beyond_fold) {
            ++beyond;
            CHECK_THAT(p.message, Catch::Contains("folds at beta"));
          }
        } else {
          CHECK_FALSE(ended);  // nothing solved past the end of the line
        }
      }
    }
  }
  CHECK(beyond > 20);
  check_balance(model, d);
}

TEST_CASE("ymd: a limited-slip clutch sticks and slips along the lines", "[ymd]") {
  const Model model(reference_vehicle(), {TyreModel::magic_formula, Differential::limited_slip});
  const YawMomentDiagram d = make_ymd(model, grid(20.0, range(-10, 10, 21), range(-6, 6, 7)));
  int stuck = 0, slipping = 0;
  for (const YmdPoint& p : d.nodes) {
    if (p.status != YmdStatus::solved) continue;
    stuck += p.state.clutch == ClutchState::stuck;
    slipping += p.state.clutch == ClutchState::slipping;
    if (p.state.clutch == ClutchState::stuck) CHECK(p.state.xi21 == Approx(p.state.xi22).margin(1e-12));
  }
  CHECK(stuck > 10);
  CHECK(slipping > 10);
  CHECK(check_balance(model, d) == stuck + slipping + static_cast<int>(d.trim.size()));
}

TEST_CASE("ymd: the metrics of a diagram", "[ymd]") {
  const Model model(reference_vehicle());
  const YawMomentDiagram d = make_ymd(model, grid(20.0, range(-10, 10, 21), range(-8, 8, 17)));
  const YmdMetrics m = ymd_metrics(d);
  CHECK(m.solved + m.empty == d.grid.nodes());
  // The limit: the solved node of largest |ay|, a left turn of the two mirror images.
  double best = 0.0;
  for (const YmdPoint& p : d.nodes) {
    if (p.status == YmdStatus::solved) best = std::max(best, std::abs(p.state.ay));
  }
  CHECK(m.limit_ay == best);
  CHECK(m.limit_ay > 0.0);
  // The trim limit lies below the constant-speed curve's limit (its fold),
  // which the trim line approaches as the steer grid gets finer.
  CurveTracer tracer(model);
  const Curve c = tracer.trace(Manoeuvre::constant_speed(20.0));
  double fold = NAN;
  for (const CurvePoint& p : c.points) {
    if (p.kind == PointKind::fold) {
      fold = p.state.ay;
      break;
    }
  }
  REQUIRE(std::isfinite(fold));
  CHECK(std::abs(m.trim_ay_max) <= fold + 1e-9);
  CHECK(std::abs(m.trim_ay_max) > 0.97 * fold);
  // In straight running a stable car has N_beta > 0 (weathercock) and N_delta > 0.
  CHECK(m.straight_dN_dbeta > 0.0);
  CHECK(m.straight_dN_ddelta > 0.0);
}

TEST_CASE("ymd: bad grids are refused with the reason", "[ymd]") {
  YmdGrid g = grid(20.0, {0.0}, {1.0});
  CHECK(g.invalid_reason().empty());
  g.speed = 0.0;
  CHECK_THAT(g.invalid_reason(), Catch::Contains("speed"));
  g = grid(20.0, {0.0, 0.0}, {1.0});
  CHECK_THAT(g.invalid_reason(), Catch::Contains("twice"));
  g = grid(20.0, {40.0}, {1.0});
  CHECK_THAT(g.invalid_reason(), Catch::Contains("|beta| <="));
  g = grid(20.0, {}, {1.0});
  CHECK_THAT(g.invalid_reason(), Catch::Contains("no sideslip"));
  YmdBuilder b{Model(reference_vehicle())};
  CHECK_THROWS_AS(b.build(grid(-1.0, {0.0}, {0.0})), OptionsError);
  YmdOptions o;
  o.max_step = 0.0;
  CHECK_THROWS_AS(YmdBuilder(Model(reference_vehicle()), o), OptionsError);
}

TEST_CASE("cornering ymd: CSV rows, --jobs 1 and 2 agree, shards merge to the whole, JSON, metrics, pictures",
          "[ymd][cli]") {
  test::TempDir dir;
  const std::vector<std::string> base = {"ymd", "--speed", "25", "--beta-deg", "-8:8:9", "--steer-deg", "-4:4:5",
                                         "--quiet"};
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run_cli(args);
  };
  REQUIRE(run({"--jobs", "1", "-o", dir.file("a.csv")}).exit_code == 0);
  REQUIRE(run({"--jobs", "2", "-o", dir.file("b.csv")}).exit_code == 0);
  const std::string a = test::read_file(dir.file("a.csv"));
  CHECK(a == test::read_file(dir.file("b.csv")));
  const test::Csv csv = test::parse_csv(a);
  const std::vector<std::string> head = {"kind", "i", "j", "beta", "delta", "u", "ay", "N", "Cn"};
  REQUIRE(csv.header.size() > head.size());
  CHECK(std::vector<std::string>(csv.header.begin(), csv.header.begin() + 9) == head);
  std::size_t nodes = 0, trims = 0;
  for (const auto& row : csv.rows) {
    CHECK(row.size() == csv.header.size());
    nodes += row[0] == "node";
    trims += row[0] == "trim";
  }
  CHECK(nodes == 45);
  CHECK(trims >= 5);
  // The library's numbers, to the last digit.
  const Model model(reference_vehicle());
  const YawMomentDiagram d = make_ymd(model, grid(25.0, range(-8, 8, 9), range(-4, 4, 5)));
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(csv.header.begin(), csv.header.end(), name) - csv.header.begin());
  };
  CHECK(std::stod(csv.rows[0][col("N")]) == d.nodes[0].N);
  CHECK(std::stod(csv.rows[0][col("dN_dbeta")]) == d.nodes[0].dN_dbeta);
  // Shards of the lines merge to the whole.
  for (int k = 0; k < 3; ++k) {
    REQUIRE(run({"--shard", std::to_string(k) + "/3", "-o", dir.file("s" + std::to_string(k) + ".csv")}).exit_code == 0);
  }
  REQUIRE(test::run_cli({"merge", dir.file("s1.csv"), dir.file("s0.csv"), dir.file("s2.csv"), "-o", dir.file("m.csv")})
              .exit_code == 0);
  CHECK(test::read_file(dir.file("m.csv")) == a);
  // JSON with the metrics; the metrics CSV.
  const test::CliResult json = run({"--format", "json", "--metrics", dir.file("metrics.csv")});
  CHECK(json.exit_code == 0);
  CHECK(json.out.find("\"rows\"") != std::string::npos);
  CHECK(json.out.find("\"kind\":\"trim\"") != std::string::npos);
  CHECK(json.out.find("\"limit_Cn\"") != std::string::npos);
  const test::Csv metrics = test::parse_csv(test::read_file(dir.file("metrics.csv")));
  REQUIRE(metrics.rows.size() == 1);
  CHECK(metrics.header.front() == "u");
  // Pictures: one diagram, and three side by side through `plot`.
  REQUIRE(run({"--plot", dir.file("ymd.svg"), "-o", dir.file("p.csv")}).exit_code == 0);
  const std::string svg = test::read_file(dir.file("ymd.svg"));
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("constant steer") != std::string::npos);
  CHECK(svg.find("trim") != std::string::npos);
  REQUIRE(run({"--differential", "open", "-o", dir.file("open.csv")}).exit_code == 0);
  const test::CliResult both = test::run_cli({"plot", dir.file("a.csv"), dir.file("open.csv"), "--label",
                                              "locked,open", "-o", dir.file("both.svg")});
  CHECK(both.exit_code == 0);
  CHECK(test::read_file(dir.file("both.svg")).find("open") != std::string::npos);
  const test::CliResult mixed = test::run_cli({"plot", dir.file("a.csv"), dir.file("metrics.csv"), "-o", dir.file("x.svg")});
  CHECK(mixed.exit_code == 2);
  CHECK_THAT(mixed.err, Catch::Contains("not a yaw moment diagram"));
  // Usage errors name the option.
  const test::CliResult no_speed = test::run_cli({"ymd", "--beta-deg", "0", "--steer-deg", "0"});
  CHECK(no_speed.exit_code == 2);
  CHECK_THAT(no_speed.err, Catch::Contains("--speed"));
  const test::CliResult bad = test::run_cli({"ymd", "--speed", "20", "--beta-deg", "0:5", "--steer-deg", "0"});
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--beta-deg 0:5"));
  const test::CliResult wide = test::run_cli({"ymd", "--speed", "20", "--beta-deg", "60", "--steer-deg", "0"});
  CHECK(wide.exit_code == 2);
  CHECK_THAT(wide.err, Catch::Contains("beta must be within"));
  const test::CliResult shard_json = run({"--shard", "0/2", "--format", "json"});
  CHECK(shard_json.exit_code == 2);
}

TEST_CASE("ymd with the full pitch balance: trim points are the quasi-steady states at ax = 0", "[ymd][gg]") {
  // The full pitch balance moves load with -m v r and the drag even at ax = 0:
  // the diagram then solves the quasi-steady model's balance (front wheels
  // rolling, the drive regime), and its trim points are that model's steady states.
  ModelOptions o;
  o.pitch_transfer = PitchTransfer::full;
  const Model model(reference_vehicle(), o);
  const YawMomentDiagram d = make_ymd(model, grid(20.0, range(-6, 6, 7), {1.0, 3.0}));
  REQUIRE(d.trim.size() >= 2);
  CurveTracer tracer(model);
  for (const YmdPoint& t : d.trim) {
    if (std::abs(t.beta) > 0.05) continue;  // the principal trim of each line
    const std::vector<SolveResult> r =
        tracer.solve_on_branch(Manoeuvre::constant_speed(20.0), BranchParameter::steer, {t.delta});
    REQUIRE(r.front().summary.converged());
    CHECK(std::abs(r.front().state.ay - t.state.ay) <= 1e-9);
    CHECK(std::abs(r.front().state.beta - t.beta) <= 1e-9);
  }
  // And they differ from the paper's pitch balance (the transfer is not zero at ax = 0).
  const YawMomentDiagram paper = make_ymd(Model(reference_vehicle()), grid(20.0, range(-6, 6, 7), {1.0, 3.0}));
  CHECK(std::abs(paper.nodes[10].N - d.nodes[10].N) > 1.0);
}
