// Maps over two inputs (map.hpp): nodes against `solve`, the limit curve
// against the folds of `sweep`, the handling surface's slopes against the
// understeer gradients of the three manoeuvres, and the closed-form plane of
// the classical theory for an open car with linear tyres.
#include "support.hpp"

#include "cornering/map/map.hpp"

using namespace cornering;

namespace {

MapGrid steer_speed_grid() {
  MapGrid g;
  g.plane = MapPlane::steer_speed;
  for (double deg : {0.5, 1.5, 2.5, 3.5, 4.5}) g.first.push_back(radians_from_degrees(deg));
  g.second = {10.0, 17.5, 25.0, 32.5, 40.0};
  return g;
}

}  // namespace

TEST_CASE("map: every node is the steady state `solve` gives at its ay, and has the node's inputs", "[map]") {
  const Model model(reference_vehicle());
  for (MapPlane plane : {MapPlane::steer_speed, MapPlane::radius_speed, MapPlane::ay_speed, MapPlane::ay_radius}) {
    MapGrid g = steer_speed_grid();
    g.plane = plane;
    if (plane == MapPlane::radius_speed) g.first = {40.0, 80.0, 160.0, 320.0};
    if (plane == MapPlane::ay_speed) g.first = {0.5, 3.0, 6.0, 8.5};
    if (plane == MapPlane::ay_radius) {
      g.first = {0.5, 3.0, 6.0, 8.5};
      g.second = {30.0, 60.0, 120.0};
    }
    MapOptions o;
    o.fold_curve = o.stability_curve = false;
    const SteadyStateMap map = make_map(model, g, o);
    REQUIRE(map.nodes.size() == g.nodes());
    int solved = 0;
    for (const MapPoint& p : map.nodes) {
      INFO(to_string(plane) << " node " << p.i << "," << p.j << ": " << p.message);
      REQUIRE(p.kind == MapPointKind::node);
      if (p.status != MapStatus::solved) {
        CHECK(!p.message.empty());
        continue;
      }
      ++solved;
      const SteadyState& s = p.state;
      // The node's inputs.
      switch (plane) {
        case MapPlane::steer_speed: CHECK(std::abs(s.delta - p.first) <= 1e-12); CHECK(s.u == Approx(p.second).epsilon(1e-14)); break;
        case MapPlane::radius_speed: CHECK(1.0 / s.rho == Approx(p.first).epsilon(1e-12)); CHECK(s.u == Approx(p.second).epsilon(1e-14)); break;
        case MapPlane::ay_speed: CHECK(s.ay == Approx(p.first).epsilon(1e-12)); CHECK(s.u == Approx(p.second).epsilon(1e-14)); break;
        case MapPlane::ay_radius: CHECK(s.ay == Approx(p.first).epsilon(1e-12)); CHECK(1.0 / s.rho == Approx(p.second).epsilon(1e-12)); break;
      }
      // `solve` at the same speed and ay: the same state.
      SteadyStateSolver solver(model, Manoeuvre::constant_speed(s.u));
      const SolveResult r = solver.solve(s.ay);
      REQUIRE(r.summary.converged());
      CHECK(std::abs(r.state.delta - s.delta) <= 1e-9);
      CHECK(std::abs(r.state.beta - s.beta) <= 1e-9);
      CHECK(std::abs(r.state.xi21 - s.xi21) <= 1e-9);
      CHECK(std::abs(r.state.rho - s.rho) <= 1e-9 * std::abs(s.rho) + 1e-15);
      const double mgl = model.vehicle().body.mass * model.vehicle().gravity * model.derived().l;
      CHECK(std::abs(r.state.Mz2 - s.Mz2) <= 1e-9 * mgl);
      CHECK(r.state.stable == s.stable);
    }
    CHECK(solved >= static_cast<int>(g.nodes()) / 2);
  }
}

TEST_CASE("map: the steer-speed MAP says where no steady state exists on the principal branch", "[map]") {
  const Model model(reference_vehicle());
  MapGrid g = steer_speed_grid();
  MapOptions o;
  o.fold_curve = o.stability_curve = false;
  const SteadyStateMap map = make_map(model, g, o);
  // At 40 m/s the constant-speed curve's steer angle peaks below 3.5 deg:
  // 3.5 and 4.5 deg have no steady state; at 10 m/s every node has one.
  auto at = [&](int i, int j) -> const MapPoint& { return map.nodes[static_cast<std::size_t>(j) * g.first.size() + i]; };
  CHECK(at(3, 4).status == MapStatus::beyond_limit);
  CHECK(at(4, 4).status == MapStatus::beyond_limit);
  for (int i = 0; i < 5; ++i) CHECK(at(i, 0).status == MapStatus::solved);
  // Along a line, ay rises with the steer angle up to where the line ends.
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i + 1 < 5; ++i) {
      if (at(i + 1, j).status == MapStatus::solved) CHECK(at(i + 1, j).state.ay > at(i, j).state.ay);
    }
  }
}

TEST_CASE("map: the limit curve agrees with the folds of the constant-speed curves at the grid speeds", "[map]") {
  const Model model(reference_vehicle());
  MapGrid g = steer_speed_grid();
  MapBuilder builder(model);
  const MapBoundaries b = builder.boundaries(g);
  INFO(b.fold_note);
  REQUIRE(b.complete);
  REQUIRE(!b.fold.empty());
  CurveTracer tracer(model);
  int checked = 0;
  for (double u : g.second) {
    const Curve curve = tracer.trace(Manoeuvre::constant_speed(u));
    const CurvePoint* fold = nullptr;
    for (const CurvePoint& p : curve.points) {
      if (p.kind == PointKind::fold) {
        fold = &p;
        break;
      }
    }
    if (!fold) continue;
    const MapPoint* cut = nullptr;
    for (const MapPoint& p : b.fold) {
      if (std::abs(p.second - u) <= 1e-12 * u) cut = &p;
    }
    INFO("u = " << u);
    REQUIRE(cut != nullptr);
    CHECK(cut->kind == MapPointKind::fold);
    CHECK(std::abs(cut->state.ay - fold->state.ay) <= 1e-8);
    CHECK(std::abs(cut->state.delta - fold->state.delta) <= 1e-8);
    CHECK(std::abs(cut->state.beta - fold->state.beta) <= 1e-8);
    ++checked;
  }
  CHECK(checked == 5);
  // The curve is ordered by speed and spans the grid's speeds above where
  // the fold leaves the model's steer range.
  for (std::size_t k = 0; k + 1 < b.fold.size(); ++k) CHECK(b.fold[k + 1].second >= b.fold[k].second);
  CHECK(b.fold.back().second == Approx(40.0).epsilon(1e-12));
  // Stability is lost before the limit at every speed of the curve.
  REQUIRE(!b.stability.empty());
  for (const MapPoint& p : b.stability) {
    CHECK(std::abs(p.state.eig_max_re) <= 1e-8);
  }
}

TEST_CASE("map: the edge of the (delta, u) region is the largest steer angle of each constant-speed curve", "[map]") {
  const Model model(reference_vehicle());
  MapGrid g = steer_speed_grid();
  MapBuilder builder(model);
  const MapBoundaries b = builder.boundaries(g);
  INFO(b.edge_note);
  REQUIRE(!b.edge.empty());
  CurveTracer tracer(model);
  int checked = 0;
  for (const MapPoint& e : b.edge) {
    CHECK(e.kind == MapPointKind::edge);
    const double u = e.second;
    if (std::none_of(g.second.begin(), g.second.end(), [&](double x) { return std::abs(x - u) <= 1e-12 * u; })) continue;
    INFO("u = " << u);
    // On the constant-speed curve at the edge's ay, the steer angle is stationary ...
    std::vector<CurvePoint> points;
    const std::vector<SolveResult> r = tracer.solve_on_branch(Manoeuvre::constant_speed(u), {e.state.ay}, &points);
    REQUIRE(r[0].summary.converged());
    CHECK(std::abs(r[0].state.delta - e.state.delta) <= 1e-9);
    CHECK(std::abs(points[0].rates.delta) <= 1e-7);
    // ... and largest: no point of the curve before its fold steers more.
    const Curve curve = tracer.trace(Manoeuvre::constant_speed(u));
    for (const CurvePoint& p : curve.points) {
      if (p.kind == PointKind::fold) break;
      CHECK(p.state.delta <= e.state.delta + 1e-12);
    }
    ++checked;
  }
  CHECK(checked == 5);
  // Just below the edge a node has its steady state, just above it none,
  // however the continuation's steps fall around the peak of the steer angle.
  for (const MapPoint& e : b.edge) {
    if (e.second != 40.0 && e.second != 25.0) continue;
    MapGrid near;
    near.first = {e.state.delta - 1e-6, e.state.delta + 1e-6};
    near.second = {e.second};
    std::vector<MapPoint> nodes;
    builder.line(near, 0, nodes);
    INFO("u = " << e.second << ", edge delta = " << e.state.delta);
    CHECK(nodes[0].status == MapStatus::solved);
    CHECK(nodes[1].status == MapStatus::beyond_limit);
  }
}

TEST_CASE("map: the handling surface's slopes are the understeer gradients of the three manoeuvres", "[map]") {
  const Model model(reference_vehicle());
  MapBuilder builder(model);
  CurveTracer tracer(model);
  for (double u : {12.0, 20.0, 30.0}) {
    for (double ay : {1.0, 4.0, 7.0}) {
      SteadyStateSolver solver(model, Manoeuvre::constant_speed(u));
      const SolveResult r = solver.solve(ay);
      REQUIRE(r.summary.converged());
      const SteadyState& s = r.state;
      const SurfaceSlopes k = builder.slopes(s);
      INFO("u = " << u << ", ay = " << ay);
      // Each manoeuvre through this state, as `sweep` traces it.
      auto swept = [&](const Manoeuvre& m, double& du_day) {
        std::vector<CurvePoint> points;
        const std::vector<SolveResult> a = tracer.solve_on_branch(m, {ay}, &points);
        REQUIRE(a[0].summary.converged());
        REQUIRE(points[0].understeer_gradient);
        const CurveRates& t = points[0].rates;
        // u^2 = ay / rho: du/d ay along the curve.
        const double rho_per_ay = t.rho / t.ay;
        du_day = (1.0 / s.rho - ay * rho_per_ay / (s.rho * s.rho)) / (2.0 * s.u);
        return *points[0].understeer_gradient;
      };
      double du_speed = 0, du_steer = 0, du_radius = 0;
      const double K_speed = swept(Manoeuvre::constant_speed(u), du_speed);
      const double K_steer = swept(Manoeuvre::constant_steer(s.delta), du_steer);
      const double K_radius = swept(Manoeuvre::constant_radius(1.0 / s.rho), du_radius);
      CHECK(std::abs(k.K_speed - K_speed) <= 1e-8);
      CHECK(std::abs(k.K_steer - K_steer) <= 1e-8);
      CHECK(std::abs(k.K_radius - K_radius) <= 1e-8);
      // The surface H(ay, u): its directional derivative along each
      // manoeuvre's curve is that manoeuvre's gradient.
      CHECK(std::abs(du_speed) <= 1e-12);
      CHECK(std::abs(k.K_speed + k.dH_du * du_steer - K_steer) <= 1e-8);
      CHECK(std::abs(k.K_speed + k.dH_du * du_radius - K_radius) <= 1e-8);
      // H(ay, rho): along constant speed rho = ay / u^2 moves.
      CHECK(std::abs(k.K_radius + k.dH_drho / (u * u) - K_speed) <= 1e-8);
      // The three differ: the handling diagram depends on the manoeuvre.
      CHECK(std::abs(k.K_speed - k.K_radius) > 1e-4);
    }
  }
}

TEST_CASE("map: an open car with linear tyres gives the plane of the classical theory", "[map][linear]") {
  Vehicle v = reference_vehicle();
  v.differential = Differential::open;
  const Model model(v, {TyreModel::linear_first_order});
  const DerivedQuantities& q = model.derived();
  MapGrid g = steer_speed_grid();
  MapOptions o;
  o.fold_curve = o.stability_curve = false;
  const SteadyStateMap map = make_map(model, g, o);
  int solved = 0;
  for (const MapPoint& p : map.nodes) {
    INFO("delta = " << p.first << ", u = " << p.second);
    // delta = (l / u^2 + K0) ay: the node's ay in closed form, and H = K0 ay.
    const double ay = p.first / (q.l / (p.second * p.second) + q.K0);
    if (p.status != MapStatus::solved) {  // linear tyres never saturate: a wheel lifts first
      CHECK(p.status == MapStatus::physical_limit);
      CHECK(ay > 10.0);
      continue;
    }
    ++solved;
    const SteadyState& s = p.state;
    CHECK(s.ay == Approx(ay).epsilon(1e-6));
    CHECK(s.delta_minus_l_rho == Approx(q.K0 * s.ay).epsilon(1e-6));
    CHECK(p.slopes.K_speed == Approx(q.K0).epsilon(1e-5));
    CHECK(p.slopes.K_steer == Approx(q.K0).epsilon(1e-5));
    CHECK(p.slopes.K_radius == Approx(q.K0).epsilon(1e-5));
    CHECK(std::abs(p.slopes.dH_du) <= 1e-6 * q.K0 * s.ay);
  }
  CHECK(solved == static_cast<int>(g.nodes()) - 2);
}

TEST_CASE("map: bad grids are refused with the reason", "[map]") {
  const Model model(reference_vehicle());
  MapGrid g = steer_speed_grid();
  g.second = {0.0, 10.0};
  CHECK_THAT(g.invalid_reason(), Catch::Contains("speed must be > 0"));
  g = steer_speed_grid();
  g.first = {1.0};
  CHECK_THAT(g.invalid_reason(), Catch::Contains("steer angle must be within"));
  g = steer_speed_grid();
  g.first.clear();
  CHECK_THAT(g.invalid_reason(), Catch::Contains("no values of delta"));
  MapBuilder b(model);
  g = steer_speed_grid();
  g.second = {-5.0};
  CHECK_THROWS_AS(b.build(g), OptionsError);
}

TEST_CASE("cornering map: CSV rows, the same nodes for --jobs 1 and 2, shards that merge to the whole", "[map][cli]") {
  test::TempDir dir;
  const std::vector<std::string> base = {"map", "--steer-deg", "0:5:6", "--speed", "10:40:7", "--quiet"};
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run_cli(args);
  };
  REQUIRE(run({"--jobs", "1", "-o", dir.file("a.csv")}).exit_code == 0);
  REQUIRE(run({"--jobs", "2", "-o", dir.file("b.csv")}).exit_code == 0);
  const std::string a = test::read_file(dir.file("a.csv"));
  CHECK(a == test::read_file(dir.file("b.csv")));
  // 42 nodes, then the curves; every row has the header's 52 fields.
  const test::Csv csv = test::parse_csv(a);
  CHECK(csv.header.size() == 52);
  std::size_t nodes = 0, folds = 0, stability = 0;
  for (const auto& row : csv.rows) {
    CHECK(row.size() == 52);
    nodes += row[0] == "node";
    folds += row[0] == "fold";
    stability += row[0] == "stability";
  }
  CHECK(nodes == 42);
  CHECK(folds > 20);
  CHECK(stability > 20);
  for (int k = 0; k < 3; ++k) {
    const std::string f = dir.file("s" + std::to_string(k) + ".csv");
    REQUIRE(run({"--shard", std::to_string(k) + "/3", "-o", f}).exit_code == 0);
  }
  REQUIRE(test::run_cli({"merge", dir.file("s2.csv"), dir.file("s0.csv"), dir.file("s1.csv"), "-o", dir.file("m.csv")})
              .exit_code == 0);
  CHECK(test::read_file(dir.file("m.csv")) == a);
  // JSON: the same nodes.
  const test::CliResult json = run({"--format", "json"});
  CHECK(json.exit_code == 0);
  CHECK(json.out.find("\"plane\": \"steer-speed\"") != std::string::npos);
  CHECK(json.out.find("{\"kind\":\"fold\"") != std::string::npos);
  // Pictures: the MAP and the handling surface; a field of one value (one
  // radius twice) draws without level curves instead of never finishing.
  REQUIRE(run({"--plot", dir.file("map.svg"), "-o", dir.file("p.csv")}).exit_code == 0);
  CHECK(test::read_file(dir.file("map.svg")).find("</svg>") != std::string::npos);
  const test::CliResult surface = test::run_cli({"map", "--ay", "0:8:9", "--radius", "50:200:4", "--quiet", "--plot",
                                                 dir.file("surface.svg"), "-o", dir.file("q.csv")});
  CHECK(surface.exit_code == 0);
  CHECK(test::read_file(dir.file("surface.svg")).find("constant steer") != std::string::npos);
  CHECK(test::run_cli({"map", "--radius", "10,1000", "--speed", "30,40", "--quiet", "--plot", dir.file("one.svg"),
                       "-o", dir.file("r.csv")})
            .exit_code == 0);
  // Usage errors name the option.
  const test::CliResult one = test::run_cli({"map", "--steer-deg", "0:5:6", "-o", dir.file("x.csv")});
  CHECK(one.exit_code == 2);
  CHECK_THAT(one.err, Catch::Contains("two inputs"));
  const test::CliResult bad = test::run_cli({"map", "--steer-deg", "0:5", "--speed", "10", "-o", dir.file("x.csv")});
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--steer-deg 0:5"));
  const test::CliResult wide = test::run_cli({"map", "--steer-deg", "0:50:6", "--speed", "10", "-o", dir.file("x.csv")});
  CHECK(wide.exit_code == 2);
  CHECK_THAT(wide.err, Catch::Contains("steer angle must be within"));
}
