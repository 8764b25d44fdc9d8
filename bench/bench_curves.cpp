// Benchmarks of whole curves, studies and maps, and of one tyre evaluation
// (bench_corrector.cpp says what the benchmarks are).
#include "bench_support.hpp"

#include <cornering/internal/tyres/magic_formula.hpp>

#include <string>

using namespace cornering;
using namespace cornering::bench;

namespace {

/// A whole constant-speed curve through its fold, one tracer reused; with
/// arg 1 the spin-held criterion instead (no eigenvalues, no stability events).
void BM_Curve(benchmark::State& state) {
  ModelOptions o;
  if (state.range(0) == 1) o.stability = StabilityCriterion::spin_held;
  CurveTracer tracer(Model(reference_vehicle(), o));
  Curve curve;
  long points = 0, solves = 0, evaluations = 0;
  for (auto _ : state) {
    tracer.trace(kManoeuvre, curve);
    points += static_cast<long>(curve.points.size());
    solves += curve.corrector_solves;
    evaluations += curve.residual_evaluations;
    benchmark::DoNotOptimize(curve.points.data());
  }
  state.counters["points/curve"] = static_cast<double>(points) / state.iterations();
  // Work per emitted point: corrector solves (steps, fold location, rejected
  // steps) and residual + Jacobian evaluations (corrector, tangents).
  state.counters["solves/point"] = static_cast<double>(solves) / static_cast<double>(points);
  state.counters["evaluations/point"] = static_cast<double>(evaluations) / static_cast<double>(points);
  // Points per second of CPU time; us per point = 1e6 / this.
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Curve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// The 30 constant-speed curves u = 10, 11, ..., 39 m/s of the whole-process
/// figures of bench/run.sh (`cornering sweep --speed 10,...,39 --jobs 1`),
/// traced in-process by one tracer: the per-point work without start-up,
/// formatting or output.
void BM_Sweep30(benchmark::State& state) {
  CurveTracer tracer{Model(reference_vehicle())};
  Curve curve;
  long points = 0;
  for (auto _ : state) {
    for (int u = 10; u < 40; ++u) {
      tracer.trace(Manoeuvre::constant_speed(u), curve);
      points += static_cast<long>(curve.points.size());
      benchmark::DoNotOptimize(curve.points.data());
    }
  }
  state.counters["points/run"] = static_cast<double>(points) / state.iterations();
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep30)->Unit(benchmark::kMillisecond);

/// A 100 x 100 MAP of the bundled car over steer 0..6 deg and speed 5..40
/// m/s on one core (the target: under a second): arg 0 the nodes
/// (100 grid lines, one continuation each, slopes at every node), arg 1 with
/// the limit and stability curves too.
void BM_Map100(benchmark::State& state) {
  MapOptions o;
  o.fold_curve = o.stability_curve = state.range(0) == 1;
  MapBuilder builder(Model(reference_vehicle()), o);
  MapGrid grid;
  for (int i = 0; i < 100; ++i) grid.first.push_back(radians_from_degrees(6.0 * i / 99));
  for (int j = 0; j < 100; ++j) grid.second.push_back(5.0 + 35.0 * j / 99);
  std::vector<MapPoint> nodes;
  long solved = 0;
  for (auto _ : state) {
    for (std::size_t j = 0; j < grid.second.size(); ++j) {
      builder.line(grid, j, nodes);
      for (const MapPoint& p : nodes) solved += p.status == MapStatus::solved;
    }
    if (state.range(0) == 1) benchmark::DoNotOptimize(builder.boundaries(grid).fold.size());
  }
  state.counters["solved_nodes/run"] = static_cast<double>(solved) / state.iterations();
}
BENCHMARK(BM_Map100)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// A yaw moment diagram of the bundled car at 20 m/s over beta and delta in
/// -10..10 deg, arg x arg nodes (21: the 50 ms target as a whole
/// process; 201: its 1 s target), one builder reused: every constant-steer
/// line, its trim points, the moment derivatives at every node.
void BM_Ymd(benchmark::State& state) {
  YmdBuilder builder{Model(reference_vehicle())};
  YmdGrid grid;
  grid.speed = 20.0;
  const int n = static_cast<int>(state.range(0));
  for (int i = 0; i < n; ++i) grid.beta.push_back(radians_from_degrees(-10.0 + 20.0 * i / (n - 1)));
  grid.delta = grid.beta;
  std::vector<YmdPoint> nodes, trim;
  long solved = 0;
  for (auto _ : state) {
    for (std::size_t j = 0; j < grid.delta.size(); ++j) {
      builder.line(grid, j, nodes, trim);
      for (const YmdPoint& p : nodes) solved += p.status == YmdStatus::solved;
    }
  }
  state.counters["solved_nodes/run"] = static_cast<double>(solved) / state.iterations();
  state.counters["nodes_per_s"] = benchmark::Counter(static_cast<double>(n) * n, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Ymd)->Arg(21)->Arg(201)->Unit(benchmark::kMillisecond);

/// The g-g envelope of the bundled car (its [brakes]) at 20 m/s: arg
/// directions, each ray a curve of the quasi-steady model to its fold
/// (points_per_s counts the rays' points, beside BM_Sweep30's).
void BM_GgEnvelope(benchmark::State& state) {
  ModelOptions o;
  o.longitudinal = true;
  const Model model(reference_vehicle(), o);
  GgOptions g;
  g.directions = static_cast<int>(state.range(0));
  long rays = 0;
  for (auto _ : state) {
    const GgEnvelope e = gg_envelope(model, 20.0, g);
    for (const GgPoint& p : e.points) rays += p.limit();
  }
  state.counters["limits/run"] = static_cast<double>(rays) / state.iterations();
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(state.range(0)),
                                                    benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GgEnvelope)->Arg(72)->Unit(benchmark::kMillisecond);

/// The 20 m/s curve of other differentials and tyres, beside the locked one
/// (arg 0, as BM_Curve/0): 1 open; 2 limited-slip with the bundled car's
/// [limited_slip] (its clutch slips, sticks and slips again: two branches and
/// three located switches); 3 the locked car on the MF 6.1 tyre of data/tyres
/// with exact slips (four .tir tyres instead of the paper's); 4 the sports
/// car as its file has it (MF 6.1, exact slips, limited-slip).
void BM_CurveVariant(benchmark::State& state) {
  const std::string data = CORNERING_DATA_DIR;
  Vehicle v = reference_vehicle();
  ModelOptions o;
  switch (state.range(0)) {
    case 1: o.differential = Differential::open; break;
    case 2: o.differential = Differential::limited_slip; break;
    case 3:
      v = parse_vehicle(reference_vehicle_toml(), kReferenceVehicleSource,
                        {{"front_tyre.property_file", data + "/tyres/pacejka_book_mf61.tir"},
                         {"rear_tyre.property_file", data + "/tyres/pacejka_book_mf61.tir"},
                         {"front_tyre.camber", "0"},
                         {"rear_tyre.camber", "0"}});
      o.differential = Differential::locked;
      break;
    case 4: v = read_vehicle_file(data + "/vehicles/sports_rwd_mf61.toml"); break;
    default: o.differential = Differential::locked; break;
  }
  CurveTracer tracer(Model(v, o));
  Curve curve;
  long points = 0;
  for (auto _ : state) {
    tracer.trace(kManoeuvre, curve);
    points += static_cast<long>(curve.points.size());
    benchmark::DoNotOptimize(curve.points.data());
  }
  state.counters["points/curve"] = static_cast<double>(points) / state.iterations();
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CurveVariant)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

/// One MF 6.1 tyre evaluation (Fx, Fy, Mz at combined slip), in doubles and
/// with the exact partials in kappa, alpha and Fz the solver chains.
void BM_MagicFormula61(benchmark::State& state) {
  static const MagicFormulaCoefficients c = read_tir_file(std::string(CORNERING_DATA_DIR) + "/tyres/pacejka_book_mf61.tir");
  double kappa = 0.02, alpha = 0.03;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      const auto f = magic_formula_forces(c, kappa, alpha, 4000.0, 0.01, 20.0, c.INFLPRES, false);
      benchmark::DoNotOptimize(f);
    } else {
      const MagicFormulaPartials f = magic_formula_partials(c, kappa, alpha, 4000.0, 0.01, 20.0, c.INFLPRES, false);
      benchmark::DoNotOptimize(f);
    }
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MagicFormula61)->Arg(0)->Arg(1);

}  // namespace
