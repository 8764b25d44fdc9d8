// Cornering under traction and braking (docs/model.md section 15): the
// quasi-steady model at ax = 0 against the paper's, its states re-evaluated
// from scratch in their regime, the drive/brake switch continuous, the g-g
// envelope against the constant-speed fold and an independent 1-D
// computation in straight running, mirror symmetry, the limited-slip clutch
// under braking, and the commands.
#include "support.hpp"

#include "cornering/gg/gg.hpp"

#include <cmath>
#include <fstream>

using namespace cornering;

namespace {

Vehicle braked(Vehicle v = reference_vehicle(), double phi = 0.65) {
  v.has_brakes = true;
  v.brakes.front_share = phi;
  return v;
}

Model quasi(const Vehicle& v, Differential d, PitchTransfer pitch = PitchTransfer::paper) {
  ModelOptions o;
  o.differential = d;
  o.longitudinal = true;
  o.pitch_transfer = pitch;
  return Model(v, o);
}

/// Every row of a state's equations, from scratch in its regime, below 1e-9 (m g, m g l).
void check_residual(const Model& model, const SteadyState& s) {
  INFO("ay = " << s.ay << ", ax = " << s.ax << ", regime " << to_string(s.regime));
  const std::vector<double> F = test::quasi_residuals(model, s, s.regime == LongitudinalRegime::brake);
  REQUIRE(!F.empty());
  for (double f : F) CHECK(std::abs(f) < 1e-9);
}

/// The largest ax of 2 (q1 Fz + q2) Fz = m ax + Fa with Fz = Fz0 + c ax (a
/// quadratic), or of its braking form: the 1-D limit of one axle's pair of
/// tyres of the paper (their peak force is D = mu Fz) with the pitch transfer.
double axle_limit(double q1, double q2, double Fz0, double c, double share, double Fa, double m, bool braking) {
  // Traction: 2 (q1 (Fz0 + c a)^2 + q2 (Fz0 + c a)) = m a + Fa, a > 0, c = m h / (2 l).
  // Braking (a < 0, |a| = b): this axle's force share * (m b - Fa) = 2 mu Fz Fz, Fz = Fz0 + c b (c signed).
  const double k = braking ? share * m : m;
  const double k0 = braking ? -share * Fa : Fa;
  // 2 q1 c^2 x^2 + (4 q1 Fz0 c + 2 q2 c - k) x + (2 q1 Fz0^2 + 2 q2 Fz0 - k0) = 0
  const double A = 2 * q1 * c * c, B = 4 * q1 * Fz0 * c + 2 * q2 * c - k, C = 2 * q1 * Fz0 * Fz0 + 2 * q2 * Fz0 - k0;
  const double disc = std::sqrt(B * B - 4 * A * C);
  const double x1 = (-B - disc) / (2 * A), x2 = (-B + disc) / (2 * A);
  // the smallest positive root: where the demand first meets the tyres' peak
  double x = INFINITY;
  for (double r : {x1, x2}) {
    if (r > 0.0) x = std::min(x, r);
  }
  return x;
}

}  // namespace

TEST_CASE("gg: the quasi-steady model at ax = 0 is the paper's model", "[gg]") {
  for (Differential d : {Differential::locked, Differential::open, Differential::limited_slip}) {
    const Model paper(reference_vehicle(), {TyreModel::magic_formula, d});
    const Model q = quasi(braked(), d);
    SteadyStateSolver a(paper, Manoeuvre::constant_speed(20.0)), b(q, Manoeuvre::constant_speed(20.0));
    for (double ay : {1.0, 4.0, 7.5}) {
      INFO(to_string(d) << ", ay = " << ay);
      const SolveResult ra = a.solve(ay), rb = b.solve(ay);
      REQUIRE(ra.summary.converged());
      REQUIRE(rb.summary.converged());
      CHECK(std::abs(ra.state.beta - rb.state.beta) <= 1e-10);
      CHECK(std::abs(ra.state.delta - rb.state.delta) <= 1e-10);
      CHECK(std::abs(ra.state.xi21 - rb.state.xi21) <= 1e-10);
      CHECK(std::abs(ra.state.Mz2 - rb.state.Mz2) <= 1e-6);
      CHECK(rb.state.regime == LongitudinalRegime::drive);
      CHECK(rb.state.kappa11 == Approx(0.0).margin(1e-15));
      CHECK(rb.state.Tb == 0.0);
      CHECK(std::abs(rb.state.T - ra.state.T) <= 1e-6);
      CHECK_FALSE(rb.state.stability_judged);  // a quasi-steady state's stability is not judged
      CHECK(ra.state.stability_judged);
      check_residual(q, rb.state);
    }
  }
}

TEST_CASE("gg: the envelope at theta = pi/2 is the fold of the constant-speed curve", "[gg]") {
  for (Differential d : {Differential::locked, Differential::open, Differential::limited_slip}) {
    for (double u : {12.0, 25.0}) {
      INFO(to_string(d) << ", u = " << u);
      const Model paper(reference_vehicle(), {TyreModel::magic_formula, d});
      CurveTracer tracer(paper);
      double fold = NAN;
      for (const CurvePoint& p : tracer.trace(Manoeuvre::constant_speed(u)).points) {
        if (p.kind == PointKind::fold) {
          fold = p.state.ay;
          break;
        }
      }
      REQUIRE(std::isfinite(fold));
      const GgPoint g = gg_ray(quasi(braked(), d), u, cornering::kPi / 2);
      REQUIRE(g.end == GgEnd::fold);
      CHECK(std::abs(g.ay - fold) <= 1e-9 * fold);
      CHECK(std::abs(g.ax) <= 1e-12);
    }
  }
}

TEST_CASE("gg: traction and braking limits in straight running match the 1-D computation", "[gg]") {
  for (double u : {10.0, 30.0}) {
    for (double phi : {0.5, 0.65, 0.8}) {
      INFO("u = " << u << ", phi = " << phi);
      const Vehicle v = braked(reference_vehicle(), phi);
      const Model model = quasi(v, Differential::locked);
      const DerivedQuantities& q = model.derived();
      const double m = v.body.mass, c = m * v.body.cg_height / (2 * q.l), Fa = v.body.drag_area * u * u / 2;
      const double R1 = v.front_axle.rolling_radius, R2 = v.rear_axle.rolling_radius;
      // Traction: the rear pair alone (the fronts roll freely).
      const double traction = axle_limit(v.rear_tyre.isotropic.q1, v.rear_tyre.isotropic.q2, q.Fz0_2, c, 1.0, Fa, m, false);
      // Braking: m b - Fa = Tb (phi / R1 + (1 - phi) / R2): each axle's share of the force.
      const double front = (phi / R1) / (phi / R1 + (1 - phi) / R2);
      const double b_front = axle_limit(v.front_tyre.isotropic.q1, v.front_tyre.isotropic.q2, q.Fz0_1, c, front, Fa, m, true);
      const double b_rear = axle_limit(v.rear_tyre.isotropic.q1, v.rear_tyre.isotropic.q2, q.Fz0_2, -c, 1 - front, Fa, m, true);
      const GgPoint t = gg_ray(model, u, 0.0), b = gg_ray(model, u, cornering::kPi);
      REQUIRE(t.end == GgEnd::fold);
      REQUIRE(b.end == GgEnd::fold);
      CHECK(t.ax == Approx(traction).epsilon(1e-8));
      CHECK(-b.ax == Approx(std::min(b_front, b_rear)).epsilon(1e-8));
      CHECK(b.state.regime == LongitudinalRegime::brake);
      CHECK(b.state.T == 0.0);
      CHECK(b.state.Tb > 0.0);
      check_residual(model, t.state);
      check_residual(model, b.state);
    }
  }
}

TEST_CASE("gg: envelopes are mirror-symmetric, every state balances, the regime switch is continuous", "[gg]") {
  for (Differential d : {Differential::locked, Differential::open, Differential::limited_slip}) {
    for (PitchTransfer pitch : {PitchTransfer::paper, PitchTransfer::full}) {
      INFO(to_string(d) << ", pitch " << to_string(pitch));
      const Model model = quasi(braked(), d, pitch);
      GgOptions o;
      o.directions = 24;
      const GgEnvelope e = gg_envelope(model, 20.0, o);
      REQUIRE(e.points.size() == 24);
      for (std::size_t k = 0; k < 24; ++k) {
        const GgPoint& p = e.points[k];
        const GgPoint& mirror = e.points[(24 - k) % 24];
        // (With the full pitch balance the car brakes into a turn past the
        // model's 0.5 rad of sideslip before the ray folds: a range end.)
        REQUIRE(p.found());
        CHECK((p.limit() || (pitch == PitchTransfer::full && p.end == GgEnd::outside_range)));
        CHECK(p.r == Approx(mirror.r).epsilon(1e-9));
        CHECK(p.ay == Approx(-mirror.ay).margin(1e-9));
        CHECK(p.ax == Approx(mirror.ax).margin(1e-9));
        CHECK(std::abs(std::remainder(std::atan2(p.ay, p.ax) - p.theta, 2 * cornering::kPi)) <= 1e-9);
        check_residual(model, p.state);
      }
      const GgMetrics m = gg_metrics(e);
      if (pitch == PitchTransfer::paper) CHECK(m.area > 100.0);
      CHECK(m.ax_traction > 4.0);
      CHECK(m.ax_braking < -7.0);
      // A ray into braking switches from drive to brake where T = Tb = 0: the
      // state there satisfies both regimes' equations.
      CurveTracer tracer(model, [] {
        ContinuationOptions c;
        c.stop_at_fold = true;
        return c;
      }());
      const Curve ray = tracer.trace(Manoeuvre::gg_ray(20.0, 0.75 * cornering::kPi));
      int switches = 0;
      for (const CurvePoint& p : ray.points) {
        if (p.kind != PointKind::brake) continue;
        ++switches;
        CHECK(p.state.regime == LongitudinalRegime::brake);
        CHECK(std::abs(p.state.T) <= 1e-6);
        CHECK(std::abs(p.state.Tb) <= 1e-6);
        for (bool braking : {false, true}) {
          const std::vector<double> F = test::quasi_residuals(model, p.state, braking);
          REQUIRE(!F.empty());
          for (double f : F) CHECK(std::abs(f) < 1e-9);
        }
      }
      CHECK(switches == 1);
    }
  }
}

TEST_CASE("gg: what the differential buys, measured", "[gg]") {
  // In straight running the axle's wheels carry equal loads: every
  // differential gives the same traction and braking limits. In a turn the
  // open axle loses: its inner wheel limits the drive (and, under braking,
  // the equal brake forces of the two rear wheels); the limited-slip clutch
  // is stuck on the traction side (the locked axle's envelope) and holds only
  // its preload under braking.
  GgOptions o;
  o.directions = 8;
  const GgEnvelope locked = gg_envelope(quasi(braked(), Differential::locked), 20.0, o);
  const GgEnvelope open = gg_envelope(quasi(braked(), Differential::open), 20.0, o);
  const GgEnvelope lsd = gg_envelope(quasi(braked(), Differential::limited_slip), 20.0, o);
  CHECK(locked.points[0].ax == Approx(open.points[0].ax).epsilon(1e-9));
  CHECK(locked.points[4].ax == Approx(open.points[4].ax).epsilon(1e-9));
  CHECK(locked.points[1].r > 1.1 * open.points[1].r);  // 45 deg: power on out of a turn
  CHECK(locked.points[3].r > 1.1 * open.points[3].r);  // 135 deg: braking into a turn
  CHECK(lsd.points[1].r == Approx(locked.points[1].r).epsilon(1e-6));
  CHECK(lsd.points[3].r < locked.points[3].r);
  CHECK(lsd.points[3].r > open.points[3].r);
  // Under braking the slipping clutch transmits its preload alone: |Td - c dw| = T0.
  const Vehicle& v = reference_vehicle();
  for (const GgPoint& p : lsd.points) {
    if (p.state.regime != LongitudinalRegime::brake || p.state.clutch != ClutchState::slipping) continue;
    const double dw = p.state.u * (p.state.xi22 - p.state.xi21) / v.rear_axle.rolling_radius;
    CHECK(std::abs(p.state.Td - v.limited_slip.viscous_coefficient * dw) == Approx(v.limited_slip.preload).epsilon(1e-8));
  }
}

TEST_CASE("gg: requests the model cannot make are refused, naming what is missing", "[gg]") {
  const Model paper(reference_vehicle());
  CHECK(check(Manoeuvre::constant_speed(20.0, 2.0), paper).value_or("").find("longitudinal") != std::string::npos);
  Vehicle no_brakes = reference_vehicle();
  no_brakes.has_brakes = false;
  const Model unbraked = quasi(no_brakes, Differential::locked);
  CHECK(check(Manoeuvre::constant_speed(20.0, -2.0), unbraked).value_or("").find("[brakes] front_share") !=
        std::string::npos);
  CHECK_FALSE(check(Manoeuvre::constant_speed(20.0, 2.0), unbraked));
  CHECK(check(Manoeuvre{ManoeuvreKind::constant_steer, 0.05, 1.0}, unbraked).value_or("").find("constant-speed") !=
        std::string::npos);
  CHECK_THROWS_AS(gg_envelope(unbraked, 20.0), OptionsError);
  CHECK_THROWS_AS(gg_envelope(paper, 20.0), OptionsError);
  // Driving needs no brakes.
  SteadyStateSolver s(unbraked, Manoeuvre::constant_speed(20.0, 0.5));
  CHECK(s.solve(3.0).summary.converged());
}

TEST_CASE("cornering gg and --ax: CSV rows, metrics, the brake key, pictures", "[gg][cli]") {
  test::TempDir dir;
  const test::CliResult gg = test::run_cli({"gg", "--speed", "15,25", "--directions", "12", "--set",
                                            "brakes.front_share=0.6", "--quiet", "-o", dir.file("gg.csv"), "--metrics",
                                            dir.file("m.csv"), "--plot", dir.file("gg.svg")});
  REQUIRE(gg.exit_code == 0);
  const test::Csv csv = test::parse_csv(test::read_file(dir.file("gg.csv")));
  REQUIRE(csv.rows.size() == 24);
  CHECK(std::vector<std::string>(csv.header.begin(), csv.header.begin() + 6) ==
        std::vector<std::string>{"speed", "theta", "ay", "ax", "r", "end"});
  for (const auto& row : csv.rows) CHECK(row[5] == "fold");
  const test::Csv m = test::parse_csv(test::read_file(dir.file("m.csv")));
  CHECK(m.rows.size() == 2);
  CHECK(test::read_file(dir.file("gg.svg")).find("</svg>") != std::string::npos);
  // Two files overlaid through `plot`.
  REQUIRE(test::run_cli({"gg", "--speed", "20", "--directions", "12", "--set", "brakes.front_share=0.6",
                         "--differential", "open", "--quiet", "-o", dir.file("open.csv")})
              .exit_code == 0);
  CHECK(test::run_cli({"plot", dir.file("gg.csv"), dir.file("open.csv"), "--label", "locked,open", "-o",
                       dir.file("both.svg")})
            .exit_code == 0);
  // The brake balance: named when missing (the bundled car's file without its [brakes]).
  std::string toml(reference_vehicle_toml());
  toml = toml.substr(0, toml.find("[brakes]")) + toml.substr(toml.find("[front_tyre]"));
  const std::string unbraked = dir.file("unbraked.toml");
  { std::ofstream(unbraked) << toml; }
  const test::CliResult none = test::run_cli({"gg", "--speed", "20", "--vehicle", unbraked, "-o", dir.file("x.csv")});
  CHECK(none.exit_code == 2);
  CHECK_THAT(none.err, Catch::Contains("brakes"));
  // --ax on solve: new columns, stable empty; refused with a steer angle.
  const test::CliResult solve = test::run_cli({"solve", "--speed", "20", "--ay", "3", "--ax", "-2", "--set",
                                               "brakes.front_share=0.6", "-o", dir.file("s.csv")});
  REQUIRE(solve.exit_code == 0);
  const test::Csv s = test::parse_csv(test::read_file(dir.file("s.csv")));
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(s.header.begin(), s.header.end(), name) - s.header.begin());
  };
  REQUIRE(col("regime") < s.header.size());
  CHECK(s.rows[0][col("regime")] == "brake");
  CHECK(s.rows[0][col("stable")].empty());
  CHECK(std::stod(s.rows[0][col("ax")]) == -2.0);
  CHECK(std::stod(s.rows[0][col("Tb")]) > 0.0);
  const test::CliResult steer = test::run_cli({"solve", "--steer-deg", "2", "--ay", "3", "--ax", "1"});
  CHECK(steer.exit_code == 2);
  CHECK_THAT(steer.err, Catch::Contains("--ax needs the constant-speed"));
  const test::CliResult nobrakes =
      test::run_cli({"solve", "--speed", "20", "--ay", "3", "--ax", "-2", "--vehicle", unbraked});
  CHECK(nobrakes.exit_code != 0);
  CHECK_THAT(nobrakes.err, Catch::Contains("[brakes] front_share"));
  const test::CliResult map_nobrakes = test::run_cli(
      {"map", "--steer-deg", "1,2", "--speed", "10,20", "--ax", "-2", "--vehicle", unbraked, "-o", dir.file("m.csv")});
  CHECK(map_nobrakes.exit_code == 2);
  CHECK_THAT(map_nobrakes.err, Catch::Contains("[brakes] front_share"));
  const test::CliResult sim = test::run_cli(
      {"simulate", "--radius", "35", "--ramp-ay", "1", "--pitch-transfer", "full", "-o", dir.file("sim.csv")});
  CHECK(sim.exit_code == 2);
  CHECK_THAT(sim.err, Catch::Contains("--pitch-transfer full"));
  // The vehicle file's keys, through vehicle show.
  const test::CliResult show = test::run_cli({"vehicle", "show", "--set", "brakes.front_share=0.6", "--set",
                                              "body.drag_height=0.4"});
  REQUIRE(show.exit_code == 0);
  CHECK_THAT(show.out, Catch::Contains("[brakes]"));
  CHECK_THAT(show.out, Catch::Contains("drag_height = 0.4"));
  const test::CliResult bad = test::run_cli({"vehicle", "show", "--set", "brakes.front_share=1.5"});
  CHECK(bad.exit_code != 0);
  CHECK_THAT(bad.err, Catch::Contains("brakes.front_share"));
}

TEST_CASE("metrics --at-ax: the largest ay at each ax, power-on gradients, traction and braking limits", "[gg][cli]") {
  test::TempDir dir;
  REQUIRE(test::run_cli({"metrics", "--speed", "20,30", "--at-ax", "-3,0,2", "--at-ay", "4", "--quiet", "-o",
                         dir.file("m.csv")})
              .exit_code == 0);
  const test::Csv m = test::parse_csv(test::read_file(dir.file("m.csv")));
  REQUIRE(m.rows.size() == 6);  // each speed at each ax, in that order
  const auto col = [&](const char* name) {
    const auto it = std::find(m.header.begin(), m.header.end(), name);
    REQUIRE(it != m.header.end());
    return static_cast<std::size_t>(it - m.header.begin());
  };
  const double axes[] = {-3, 0, 2};
  for (std::size_t r = 0; r < 6; ++r) {
    INFO("row " << r);
    const double u = r < 3 ? 20.0 : 30.0, ax = axes[r % 3];
    CHECK(std::stod(m.rows[r][col("held")]) == u);
    CHECK(std::stod(m.rows[r][col("ax")]) == ax);
    CHECK(m.rows[r][col("ay_stability_loss")].empty());  // quasi-steady states: stability not judged
    // The limit is the largest ay of the curve at (u, ax): the quasi-steady curve's fold.
    const Model model = quasi(reference_vehicle(), Differential::locked);
    CurveTracer tracer(model);
    double fold = NAN;
    for (const CurvePoint& p : tracer.trace(Manoeuvre::constant_speed(u, ax)).points) {
      if (p.kind == PointKind::fold) {
        fold = p.state.ay;
        break;
      }
    }
    CHECK(std::stod(m.rows[r][col("ay_limit")]) == Approx(fold).epsilon(1e-12));
    // Traction and braking limits: the g-g rays at theta = 0 and pi of this speed.
    CHECK(std::stod(m.rows[r][col("ax_traction")]) == Approx(gg_ray(model, u, 0.0).ax).epsilon(1e-12));
    CHECK(std::stod(m.rows[r][col("ax_braking")]) == Approx(gg_ray(model, u, cornering::kPi).ax).epsilon(1e-12));
  }
  // At ax = 0 the limit is the paper's model's; with --ax the same row as --at-ax.
  const test::CliResult paper = test::run_cli({"metrics", "--speed", "20", "--at-ay", "4", "--quiet"});
  const test::Csv p = test::parse_csv(paper.out);
  CHECK(std::stod(p.rows[0][col("ay_limit")]) == Approx(std::stod(m.rows[1][col("ay_limit")])).epsilon(1e-12));
  CHECK(p.rows[0][col("ax_traction")].empty());  // the paper's model has none
  const test::CliResult power = test::run_cli({"metrics", "--speed", "20", "--ax", "2", "--at-ay", "4", "--quiet"});
  const test::Csv w = test::parse_csv(power.out);
  CHECK(w.rows[0][col("understeer_gradient_at_4")] == m.rows[2][col("understeer_gradient_at_4")]);
  CHECK(w.rows[0][col("ay_limit")] == m.rows[2][col("ay_limit")]);
  // Power on, the locked car understeers less at 4 m/s^2 (load to the rear, the locked axle's Mz2).
  CHECK(std::stod(m.rows[2][col("understeer_gradient_at_4")]) < std::stod(m.rows[1][col("understeer_gradient_at_4")]));
  const test::CliResult both = test::run_cli({"metrics", "--speed", "20", "--ax", "1", "--at-ax", "2"});
  CHECK(both.exit_code == 2);
  const test::CliResult steer = test::run_cli({"metrics", "--steer-deg", "2", "--at-ax", "2"});
  CHECK(steer.exit_code == 2);
  CHECK_THAT(steer.err, Catch::Contains("--at-ax needs the constant-speed"));
}

TEST_CASE("map --ax: every node is the quasi-steady state at its speed, ax and ay, the limit curve its fold", "[gg][map]") {
  const Model model = quasi(reference_vehicle(), Differential::locked);
  MapGrid g;
  g.plane = MapPlane::ay_speed;
  g.first = {1.0, 3.0, 5.0, 7.0};
  g.second = {12.0, 20.0, 28.0};
  for (double ax : {2.0, -3.0}) {
    MapOptions o;
    o.ax = ax;
    const SteadyStateMap map = make_map(model, g, o);
    int solved = 0;
    for (const MapPoint& p : map.nodes) {
      INFO("ax = " << ax << ", node " << p.i << "," << p.j << ": " << p.message);
      REQUIRE(p.status == MapStatus::solved);
      ++solved;
      CHECK(p.state.ax == ax);
      SteadyStateSolver solver(model, Manoeuvre::constant_speed(p.state.u, ax));
      const SolveResult r = solver.solve(p.state.ay);
      REQUIRE(r.summary.converged());
      CHECK(std::abs(r.state.delta - p.state.delta) <= 1e-9);
      CHECK(std::abs(r.state.beta - p.state.beta) <= 1e-9);
      check_residual(model, p.state);
    }
    CHECK(solved == 12);
    CHECK(map.boundaries.stability.empty());  // not judged: no stability curve
    // The limit curve at each grid speed: the fold of that speed's curve at this ax.
    CurveTracer tracer(model);
    for (double u : g.second) {
      double fold = NAN;
      for (const CurvePoint& c : tracer.trace(Manoeuvre::constant_speed(u, ax)).points) {
        if (c.kind == PointKind::fold) {
          fold = c.state.ay;
          break;
        }
      }
      REQUIRE(std::isfinite(fold));
      bool cut = false;
      for (const MapPoint& f : map.boundaries.fold) {
        if (std::abs(f.state.u - u) <= 1e-9 * u) {
          cut = true;
          CHECK(f.state.ay == Approx(fold).epsilon(1e-8));
        }
      }
      CHECK(cut);
    }
  }
  MapOptions bad;
  bad.ax = 1.0;
  CHECK_THROWS_AS(MapBuilder(Model(reference_vehicle()), bad), OptionsError);  // the paper's model: no ax
}
