// The result types (see columns.hpp): one line per column, one table per
// result type.
#include "cornering/io/columns.hpp"

#include <cmath>
#include <initializer_list>

namespace cornering {

namespace {

using S = SteadyState;
using P = CurvePoint;

// clang-format off
/// A numeric column from a member.
#define CORNERING_NUMBER(member, unit, meaning) \
  Column<S>{#member, unit, meaning, ColumnType::number, [](const S& s) { return s.member; }}
/// The same with the axis label of a picture (plot.hpp: the plot adds the unit).
#define CORNERING_PLOTTED(member, unit, meaning, label) \
  Column<S>{#member, unit, meaning, ColumnType::number, [](const S& s) { return s.member; }, nullptr, label}
// clang-format on

/// An optional value as a number, NaN (an empty field) where there is none.
double or_nan(const std::optional<double>& x) { return x ? *x : NAN; }

}  // namespace

const std::vector<Column<SteadyState>>& steady_state_columns() {
  static const std::vector<Column<S>> columns = {
      {"manoeuvre", "", "what is held: speed, steer or radius", ColumnType::text, nullptr,
       [](const S& s) { return to_string(s.manoeuvre.kind); }},
      {"held", "m/s, rad or m", "the held value: u [m/s], delta [rad] or R [m]", ColumnType::number,
       [](const S& s) { return s.manoeuvre.held; }},
      CORNERING_PLOTTED(ay, "m/s^2", "lateral acceleration u^2 / R", "lateral acceleration a_y"),
      CORNERING_NUMBER(u, "m/s", "forward speed"),
      CORNERING_PLOTTED(beta, "rad", "sideslip angle of the centre of mass, v / u", "sideslip angle β"),
      CORNERING_NUMBER(rho, "1/m", "path curvature 1 / R"),
      CORNERING_PLOTTED(delta, "rad", "front steer angle", "delta"),
      CORNERING_PLOTTED(delta_minus_l_rho, "rad", "handling-diagram ordinate delta - l / R = alpha1 - alpha2, eq. (31)",
                        "δ − l/R"),
      CORNERING_PLOTTED(alpha1, "rad", "front axle slip angle, eq. (9)", "alpha1"),
      CORNERING_PLOTTED(alpha2, "rad", "rear axle slip angle, eq. (9)", "alpha2"),
      CORNERING_NUMBER(xi21, "-", "rear left wheel spin omega R2 / u - 1, eq. (7)"),
      CORNERING_NUMBER(xi22, "-", "rear right wheel spin omega R2 / u - 1, eq. (7)"),
      CORNERING_PLOTTED(Mz2, "N m", "yaw moment of the rear longitudinal forces, eq. (4)",
                        "yaw moment of the rear longitudinal forces M_{z2}"),
      CORNERING_NUMBER(Fx21, "N", "rear left longitudinal force"),
      CORNERING_NUMBER(Fx22, "N", "rear right longitudinal force"),
      CORNERING_NUMBER(Fy1, "N", "front axle lateral force, eq. (3)"),
      CORNERING_NUMBER(Fy2, "N", "rear axle lateral force, eq. (3)"),
      CORNERING_NUMBER(Fz11, "N", "front left vertical load, eq. (18)"),
      CORNERING_NUMBER(Fz12, "N", "front right vertical load, eq. (18)"),
      CORNERING_NUMBER(Fz21, "N", "rear left vertical load, eq. (18)"),
      CORNERING_NUMBER(Fz22, "N", "rear right vertical load, eq. (18)"),
      CORNERING_NUMBER(T, "N m", "drive torque that holds the state, Fx2 R2"),
      CORNERING_NUMBER(Td, "N m", "locking torque T21 - T22 = (Fx21 - Fx22) R2: > 0 when the left wheel gets more"),
      {"clutch", "", "a limited-slip differential's clutch: stuck or slipping (empty for locked and open)",
       ColumnType::text, nullptr, [](const S& s) { return to_string(s.clutch); }},
      {"tyre_limit", "",
       "the first tyre-file limit a wheel is outside of, e.g. KPUMAX@21 (forces extrapolated); empty within them",
       ColumnType::text, nullptr, [](const S& s) { return s.tyre_limit; }},
      {"stable", "",
       "1 if the steady state is asymptotically stable (steer and drive torque held); empty for a quasi-steady "
       "state (ax != 0), which is not an equilibrium",
       ColumnType::flag, [](const S& s) { return s.stability_judged ? (s.stable ? 1.0 : 0.0) : NAN; }},
      {"eig_max_re", "1/s", "largest real part of the eigenvalues of the equations of motion",
       ColumnType::optional_number, [](const S& s) { return s.eig_max_re; }},
      {"wn", "rad/s", "natural frequency of the lateral (sideslip-yaw) pair; empty where it is real",
       ColumnType::optional_number, [](const S& s) { return s.wn; }},
      {"zeta", "-", "damping ratio of the lateral pair; empty where it is real", ColumnType::optional_number,
       [](const S& s) { return s.zeta; }},
      CORNERING_NUMBER(ax, "m/s^2", "longitudinal acceleration du/dt (> 0 accelerating, < 0 braking): 0 at steady state"),
      CORNERING_NUMBER(Tb, "N m", "brake torque of the four wheels, shared by the brake balance (0 while driving)"),
      CORNERING_NUMBER(kappa11, "-", "front left longitudinal slip (< 0 braking; 0 rolling freely)"),
      CORNERING_NUMBER(kappa12, "-", "front right longitudinal slip"),
      CORNERING_NUMBER(Fx11, "N", "front left longitudinal force in body axes (with the turned wheel's side force)"),
      CORNERING_NUMBER(Fx12, "N", "front right longitudinal force in body axes"),
      {"regime", "", "drive (the drive torque T >= 0, the front wheels rolling) or brake (T = 0, the brakes)",
       ColumnType::text, nullptr, [](const S& s) { return to_string(s.regime); }},
  };
  return columns;
}

#undef CORNERING_NUMBER
#undef CORNERING_PLOTTED

const std::vector<Column<CurvePoint>>& curve_point_columns() {
  static const std::vector<Column<P>> columns = {
      {"understeer_gradient", "rad s^2/m", "K = d(delta - l rho)/d ay along the manoeuvre, eq. (34); empty at a fold",
       ColumnType::optional_number, [](const P& p) { return p.understeer_gradient ? *p.understeer_gradient : NAN; },
       nullptr, "understeer gradient K"},
      {"point", "",
       "start, regular, fold, stability (a change of stable), stick or slip (a limited-slip clutch locks or lets go) "
       "or end",
       ColumnType::text, nullptr, [](const P& p) { return to_string(p.kind); }},
  };
  return columns;
}

const std::vector<Column<MapPoint>>& map_point_columns() {
  using R = MapPoint;
  static const std::vector<Column<R>> columns = {
      {"kind", "",
       "node (a grid node), fold (the limit curve: the handling curves fold), stability (max Re lambda = 0) or edge "
       "(the largest steer angle at a speed: the (delta, u) map folds back)",
       ColumnType::text, nullptr, [](const R& p) { return to_string(p.kind); }},
      {"plane", "", "the map's inputs: steer-speed, radius-speed, ay-speed or ay-radius", ColumnType::text, nullptr,
       [](const R& p) { return to_string(p.plane); }},
      {"i", "-", "a node's index along its grid line (the first input); empty on a curve", ColumnType::optional_number,
       [](const R& p) { return p.i >= 0 ? double(p.i) : NAN; }},
      {"j", "-", "a node's grid line (the second input); empty on a curve", ColumnType::optional_number,
       [](const R& p) { return p.j >= 0 ? double(p.j) : NAN; }},
      {"branch", "-", "a curve point's curve (0, 1, ...); empty for a node", ColumnType::optional_number,
       [](const R& p) { return p.branch >= 0 ? double(p.branch) : NAN; }},
      {"x", "rad, m or m/s^2", "the first input: delta [rad], R [m] or ay [m/s^2], as the plane says",
       ColumnType::number, [](const R& p) { return p.first; }},
      {"y", "m/s or m", "the second input: u [m/s], or R [m] in the ay-radius plane", ColumnType::number,
       [](const R& p) { return p.second; }},
      {"status", "",
       "solved, beyond-limit, outside-range, physical-limit, not-converged or invalid; the state is empty unless "
       "solved",
       ColumnType::text, nullptr, [](const R& p) { return to_string(p.status); }},
  };
  return columns;
}

const std::vector<Column<MapPoint>>& map_slope_columns() {
  using R = MapPoint;
  static const std::vector<Column<R>> columns = {
      {"K_speed", "rad s^2/m", "dH/d ay at constant speed (H = delta - l rho): the constant-speed understeer gradient",
       ColumnType::optional_number, [](const R& p) { return p.slopes.K_speed; }},
      {"K_steer", "rad s^2/m", "dH/d ay at constant steer angle", ColumnType::optional_number,
       [](const R& p) { return p.slopes.K_steer; }},
      {"K_radius", "rad s^2/m", "dH/d ay at constant radius", ColumnType::optional_number,
       [](const R& p) { return p.slopes.K_radius; }},
      {"dH_du", "rad s/m", "dH/du at constant ay: with K_speed, the gradient of the handling surface over (ay, u)",
       ColumnType::optional_number, [](const R& p) { return p.slopes.dH_du; }},
      {"dH_drho", "rad m", "dH/d rho at constant ay: with K_radius, the gradient of the surface over (ay, rho)",
       ColumnType::optional_number, [](const R& p) { return p.slopes.dH_drho; }},
  };
  return columns;
}

const std::vector<Column<SimulationSample>>& simulation_columns() {
  using R = SimulationSample;
  // clang-format off
#define CORNERING_SAMPLE(member, unit, meaning) \
  Column<R>{#member, unit, meaning, ColumnType::number, [](const R& s) { return s.member; }}
  // clang-format on
  static const std::vector<Column<R>> columns = {
      CORNERING_SAMPLE(t, "s", "time"),
      CORNERING_SAMPLE(u, "m/s", "forward speed"),
      CORNERING_SAMPLE(v, "m/s", "lateral speed of the centre of mass"),
      CORNERING_SAMPLE(r, "rad/s", "yaw rate"),
      CORNERING_SAMPLE(omega21, "rad/s", "rear left wheel spin"),
      CORNERING_SAMPLE(omega22, "rad/s", "rear right wheel spin"),
      CORNERING_SAMPLE(delta, "rad", "front steer angle"),
      Column<R>{"T", "N m", "drive torque", ColumnType::number, [](const R& s) { return s.torque; }},
      CORNERING_SAMPLE(ay, "m/s^2", "lateral acceleration (Fy1 + Fy2) / m"),
      CORNERING_SAMPLE(beta, "rad", "sideslip angle v / u"),
      CORNERING_SAMPLE(rho, "1/m", "path curvature r / u"),
      CORNERING_SAMPLE(delta_minus_l_rho, "rad", "handling-diagram ordinate delta - l rho"),
      CORNERING_SAMPLE(xi21, "-", "rear left wheel spin omega R2 / u - 1"),
      CORNERING_SAMPLE(xi22, "-", "rear right wheel spin omega R2 / u - 1"),
      CORNERING_SAMPLE(Mz2, "N m", "yaw moment of the rear longitudinal forces"),
      CORNERING_SAMPLE(Fz11, "N", "front left vertical load"),
      CORNERING_SAMPLE(Fz12, "N", "front right vertical load"),
      CORNERING_SAMPLE(Fz21, "N", "rear left vertical load"),
      CORNERING_SAMPLE(Fz22, "N", "rear right vertical load"),
  };
#undef CORNERING_SAMPLE
  return columns;
}

// ---- The result types ------------------------------------------------------

const Table<SteadyState>& steady_state_table() {
  static const Table<S> table = Table<S>("steady state").add(steady_state_columns());
  return table;
}

const Table<SteadyState>& solve_table() {
  static const Table<S> table = Table<S>("steady state of a study").add(steady_state_columns()).keys();
  return table;
}

const Table<SolveFailure>& solve_failure_table() {
  using R = SolveFailure;
  static const std::vector<Column<R>> columns = {
      {"manoeuvre", "", "what is held: speed, steer or radius", ColumnType::text, nullptr,
       [](const R& f) { return to_string(f.manoeuvre.kind); }},
      {"held", "m/s, rad or m", "the held value: u [m/s], delta [rad] or R [m]", ColumnType::number,
       [](const R& f) { return f.manoeuvre.held; }},
      {"ay", "m/s^2", "the lateral acceleration asked for", ColumnType::number, [](const R& f) { return f.ay; }},
      {"message", "", "why there is no steady state", ColumnType::text, nullptr,
       [](const R& f) { return std::string_view(f.message); }},
  };
  static const Table<R> table = Table<R>("failed request").add(columns).keys();
  return table;
}

const Table<CurvePoint>& curve_point_table() {
  static const Table<P> table =
      Table<P>("curve point").add(steady_state_table(), [](const P& p) { return &p.state; }).add(curve_point_columns());
  return table;
}

const Table<CurveRow>& curve_table() {
  using R = CurveRow;
  static const std::vector<Column<R>> id = {
      {"curve", "", "the curve's number in the run", ColumnType::integer, [](const R& r) { return double(r.curve); }},
  };
  static const Table<R> table =
      Table<R>("curve row").add(id).add(curve_point_table(), [](const R& r) { return r.point; }).labels().keys();
  return table;
}

const Table<CurveSummary>& curve_summary_table() {
  using R = CurveSummary;
  static const std::vector<Column<R>> head = {
      {"curve", "", "the curve's number in the run", ColumnType::integer, [](const R& r) { return double(r.curve); }},
      {"manoeuvre", "", "what is held: speed, steer or radius", ColumnType::text, nullptr,
       [](const R& r) { return to_string(r.traced->manoeuvre.kind); }},
      {"held", "m/s, rad or m", "the held value: u [m/s], delta [rad] or R [m]", ColumnType::number,
       [](const R& r) { return r.traced->manoeuvre.held; }},
  };
  static const std::vector<Column<R>> tail = {
      {"stop", "", "why the curve ended", ColumnType::text, nullptr,
       [](const R& r) { return to_string(r.traced->stop); }},
      {"stop_message", "", "the stop in words", ColumnType::text, nullptr,
       [](const R& r) { return std::string_view(r.traced->stop_message); }},
      {"complete", "", "whether the curve ended normally (not by a numerical failure)", ColumnType::flag,
       [](const R& r) { return r.traced->complete() ? 1.0 : 0.0; }},
  };
  static const Table<R> table = Table<R>("curve").add(head).labels().keys().add(tail);
  return table;
}

const Table<MapPoint>& map_table() {
  using R = MapPoint;
  static const std::vector<Column<R>> message = {
      {"message", "", "why the node has no steady state", ColumnType::text, nullptr,
       [](const R& p) { return std::string_view(p.message); }},
  };
  static const Table<R> unsolved = Table<R>("map node without a steady state").add(message);
  static const Table<R> table =
      Table<R>("map row")
          .add(map_point_columns())
          .add(steady_state_table(), [](const R& p) { return p.status == MapStatus::solved ? &p.state : nullptr; },
               {"state"})
          .add(map_slope_columns())
          .add(unsolved, [](const R& p) { return p.status == MapStatus::solved ? nullptr : &p; }, {"", Formats::json})
          .labels(Formats::csv);
  return table;
}

namespace {

/// The columns of a steady state a yaw moment diagram's node reports (its
/// inputs beta, delta and u are the node's own; it is not an equilibrium, so
/// no manoeuvre, stability or handling-diagram ordinate), in `names`' order.
std::vector<Column<SteadyState>> state_columns(std::initializer_list<std::string_view> names) {
  std::vector<Column<SteadyState>> out;
  for (std::string_view n : names) {
    for (const Column<SteadyState>& c : steady_state_columns()) {
      if (c.name == n) out.push_back(c);
    }
  }
  return out;
}

}  // namespace

const Table<YmdPoint>& ymd_table() {
  using R = YmdPoint;
  static const std::vector<Column<R>> head = {
      {"kind", "", "node (a grid node) or trim (N = 0 on a constant-steer line: a steady state)", ColumnType::text,
       nullptr, [](const R& p) { return to_string(p.kind); }},
      {"i", "-", "a node's index in the sideslip grid; empty for a trim point", ColumnType::optional_number,
       [](const R& p) { return p.i >= 0 ? double(p.i) : NAN; }},
      {"j", "-", "the constant-steer line: the index in the steer grid", ColumnType::optional_number,
       [](const R& p) { return p.j >= 0 ? double(p.j) : NAN; }},
      {"beta", "rad", "sideslip angle of the centre of mass, v / u (held)", ColumnType::number,
       [](const R& p) { return p.beta; }, nullptr, "sideslip angle β"},
      {"delta", "rad", "road steer angle of the front wheels (held)", ColumnType::number,
       [](const R& p) { return p.delta; }, nullptr, "steer angle δ"},
      {"u", "m/s", "forward speed (held)", ColumnType::number, [](const R& p) { return p.u; }},
  };
  static const std::vector<Column<SteadyState>> ay = state_columns({"ay"});
  static const std::vector<Column<SteadyState>> rest = state_columns(
      {"rho", "alpha1", "alpha2", "xi21", "xi22", "Mz2", "Fx21", "Fx22", "Fy1", "Fy2", "Fz11", "Fz12", "Fz21", "Fz22",
       "T", "Td", "clutch", "tyre_limit"});
  static const std::vector<Column<R>> moment = {
      {"N", "N m", "yaw moment left over, Fy1 a1 - Fy2 a2 + Mz2: > 0 turns the car further left", ColumnType::number,
       [](const R& p) { return p.N; }, nullptr, "yaw moment N"},
      {"Cn", "-", "yaw moment coefficient N / (m g l)", ColumnType::number, [](const R& p) { return p.Cn; }, nullptr,
       "yaw moment coefficient C_N"},
  };
  static const std::vector<Column<R>> derivatives = {
      {"dN_dbeta", "N m/rad", "stability moment derivative dN/dbeta at constant delta (ay, spins, Mz2 re-solved)",
       ColumnType::optional_number, [](const R& p) { return p.dN_dbeta; }},
      {"dN_ddelta", "N m/rad", "control moment derivative dN/ddelta at constant beta (ay, spins, Mz2 re-solved)",
       ColumnType::optional_number, [](const R& p) { return p.dN_ddelta; }},
  };
  static const std::vector<Column<R>> tail = {
      {"status", "",
       "solved, beyond-fold (past the fold of its line), physical-limit (a wheel lifts first), outside-range or "
       "not-converged; the state is empty unless solved",
       ColumnType::text, nullptr, [](const R& p) { return to_string(p.status); }},
      {"message", "", "why the node has nothing; empty when solved", ColumnType::text, nullptr,
       [](const R& p) { return std::string_view(p.message); }},
  };
  static const Table<SteadyState> ay_part = Table<SteadyState>("ymd lateral acceleration").add(ay);
  static const Table<SteadyState> state_part = Table<SteadyState>("ymd state").add(rest);
  static const Table<R> moment_part = Table<R>("ymd moment").add(moment);
  static const Table<R> derivative_part = Table<R>("ymd derivatives").add(derivatives);
  auto state = [](const R& p) { return p.status == YmdStatus::solved ? &p.state : nullptr; };
  auto solved = [](const R& p) { return p.status == YmdStatus::solved ? &p : nullptr; };
  static const Table<R> table = Table<R>("yaw moment diagram row")
                                    .add(head)
                                    .add(ay_part, +state)
                                    .add(moment_part, +solved)
                                    .add(state_part, +state)
                                    .add(derivative_part, +solved)
                                    .add(tail)
                                    .labels(Formats::csv);
  return table;
}

const Table<YmdMetrics>& ymd_metrics_table() {
  using R = YmdMetrics;
  // clang-format off
#define CORNERING_YMD(member, unit, meaning) \
  Column<R>{#member, unit, meaning, ColumnType::optional_number, [](const R& m) { return m.member; }}
  // clang-format on
  static const std::vector<Column<R>> columns = {
      Column<R>{"u", "m/s", "the diagram's speed", ColumnType::number, [](const R& m) { return m.speed; }},
      CORNERING_YMD(trim_ay_max, "m/s^2", "the trim point of largest |ay| (within the grid's steer angles)"),
      CORNERING_YMD(trim_delta, "rad", "its steer angle"),
      CORNERING_YMD(trim_beta, "rad", "its sideslip angle"),
      CORNERING_YMD(trim_dN_dbeta, "N m/rad", "the stability moment derivative there"),
      CORNERING_YMD(trim_dN_ddelta, "N m/rad", "the control moment derivative there"),
      CORNERING_YMD(limit_ay, "m/s^2", "the diagram's limit: the solved node of largest |ay|"),
      CORNERING_YMD(limit_Cn, "-", "the yaw moment coefficient there (the limit balance: > 0 turns in further)"),
      CORNERING_YMD(limit_beta, "rad", "its sideslip angle"),
      CORNERING_YMD(limit_delta, "rad", "its steer angle"),
      CORNERING_YMD(straight_dN_dbeta, "N m/rad", "the stability moment derivative in straight running (ay = 0)"),
      CORNERING_YMD(straight_dN_ddelta, "N m/rad", "the control moment derivative in straight running (ay = 0)"),
      Column<R>{"solved", "-", "nodes with a balance", ColumnType::integer, [](const R& m) { return double(m.solved); }},
      Column<R>{"empty", "-", "nodes without one", ColumnType::integer, [](const R& m) { return double(m.empty); }},
  };
#undef CORNERING_YMD
  static const Table<R> table = Table<R>("yaw moment diagram metrics").add(columns).labels(Formats::csv);
  return table;
}

const Table<GgPoint>& gg_table() {
  using R = GgPoint;
  static const std::vector<Column<R>> head = {
      {"speed", "m/s", "forward speed of the envelope", ColumnType::number, [](const R& p) { return p.speed; }},
      {"theta", "rad", "direction of the ray: (ay, ax) = r (sin theta, cos theta); 0 traction, pi braking",
       ColumnType::number, [](const R& p) { return p.theta; }},
      {"ay", "m/s^2", "lateral acceleration of the envelope, r sin theta", ColumnType::optional_number,
       [](const R& p) { return p.ay; }, nullptr, "lateral acceleration a_y"},
      {"ax", "m/s^2", "longitudinal acceleration of the envelope, r cos theta", ColumnType::optional_number,
       [](const R& p) { return p.ax; }, nullptr, "longitudinal acceleration a_x"},
      {"r", "m/s^2", "the envelope's radius along the ray: the largest r with quasi-steady states all along it",
       ColumnType::optional_number, [](const R& p) { return p.r; }},
      {"end", "", "fold (the continuation in r folds), physical-limit, outside-range, not-converged or interrupted",
       ColumnType::text, nullptr, [](const R& p) { return to_string(p.end); }},
  };
  static const std::vector<Column<R>> tail = {
      {"message", "", "how the ray ended, where it did not fold", ColumnType::text, nullptr,
       [](const R& p) { return std::string_view(p.message); }},
  };
  // The state there without what the head says already (its speed, ay, ax).
  static const std::vector<Column<SteadyState>> rest = [] {
    std::vector<Column<SteadyState>> out;
    for (const Column<SteadyState>& c : steady_state_columns()) {
      if (c.name != "manoeuvre" && c.name != "held" && c.name != "ay" && c.name != "ax" && c.name != "u") {
        out.push_back(c);
      }
    }
    return out;
  }();
  static const Table<SteadyState> state = Table<SteadyState>("g-g envelope state").add(rest);
  static const Table<R> table = Table<R>("g-g envelope point")
                                    .add(head)
                                    .add(state, [](const R& p) { return p.found() ? &p.state : nullptr; }, {"state"})
                                    .add(tail)
                                    .labels(Formats::csv);
  return table;
}

const Table<GgMetrics>& gg_metrics_table() {
  using R = GgMetrics;
  static const std::vector<Column<R>> columns = {
      {"speed", "m/s", "forward speed", ColumnType::number, [](const R& m) { return m.speed; }},
      {"area", "m^2/s^4", "area of the envelope in the (ay, ax) plane; empty unless every ray found its limit",
       ColumnType::optional_number, [](const R& m) { return m.area; }},
      {"ax_traction", "m/s^2", "the traction limit: the largest ax at ay = 0", ColumnType::optional_number,
       [](const R& m) { return m.ax_traction; }},
      {"ax_braking", "m/s^2", "the braking limit: the most negative ax at ay = 0", ColumnType::optional_number,
       [](const R& m) { return m.ax_braking; }},
      {"ay_max", "m/s^2", "the largest ay of the envelope", ColumnType::optional_number,
       [](const R& m) { return m.ay_max; }},
      {"ax_at_ay_max", "m/s^2", "the ax there", ColumnType::optional_number, [](const R& m) { return m.ax_at_ay_max; }},
  };
  static const Table<R> table = Table<R>("g-g envelope metrics").add(columns).labels(Formats::csv);
  return table;
}

const Table<SimulationSample>& simulation_table() {
  static const Table<SimulationSample> table = Table<SimulationSample>("simulation sample").add(simulation_columns());
  return table;
}

const Table<TyreEvaluation>& tyre_table() {
  using R = TyreEvaluation;
  // clang-format off
#define CORNERING_TYRE(member, unit, meaning) \
  Column<R>{#member, unit, meaning, ColumnType::number, [](const R& e) { return e.member; }}
  // clang-format on
  static const std::vector<Column<R>> columns = {
      CORNERING_TYRE(Fz, "N", "vertical load"),
      CORNERING_TYRE(kappa, "-", "longitudinal slip (> 0 driving)"),
      CORNERING_TYRE(alpha, "rad", "slip angle, ISO-W"),
      CORNERING_TYRE(gamma, "rad", "inclination angle, ISO-W"),
      CORNERING_TYRE(Vx, "m/s", "forward speed of the wheel centre"),
      CORNERING_TYRE(Fx, "N", "longitudinal force, combined slip"),
      CORNERING_TYRE(Fy, "N", "lateral force, combined slip"),
      Column<R>{"Mz", "N m", "aligning moment; empty for the isotropic tyres, which have none",
                ColumnType::optional_number, [](const R& e) { return e.Mz; }},
      Column<R>{"tyre_limit", "", "the first property-file limit the inputs are outside of (forces extrapolated)",
                ColumnType::text, nullptr, [](const R& e) { return e.limit; }},
  };
#undef CORNERING_TYRE
  static const Table<R> table = Table<R>("tyre evaluation").add(columns);
  return table;
}

MetricsRow::MetricsRow(long long id, const CurveMetrics& m, const CarSpeeds& s, double g)
    : curve(id), metrics(&m), speeds(&s), gravity(g) {
  for (const MetricsAtAy& a : m.at) at.push_back({&a, g});
}

Table<MetricsRow> metrics_table(const std::vector<std::string>& at_labels) {
  using R = MetricsRow;
  using A = MetricsAtAyRow;
  // The state at the limit, NaN (empty) where there is none.
  static auto limit = [](const R& r, double SteadyState::*member) {
    return r.metrics->limit ? r.metrics->limit->state.*member : NAN;
  };
  // clang-format off
#define CORNERING_LIMIT(member, unit, meaning) \
  Column<R>{#member "_limit", unit, meaning, ColumnType::optional_number, \
            [](const R& r) { return limit(r, &SteadyState::member); }}
  // clang-format on
  static const std::vector<Column<R>> head = {
      {"curve", "", "the curve's number in the run", ColumnType::optional_number,
       [](const R& r) { return double(r.curve); }},
      {"manoeuvre", "", "what is held: speed, steer or radius", ColumnType::text, nullptr,
       [](const R& r) { return to_string(r.metrics->manoeuvre.kind); }},
      {"held", "m/s, rad or m", "the held value: u [m/s], delta [rad] or R [m]", ColumnType::optional_number,
       [](const R& r) { return r.metrics->manoeuvre.held; }},
  };
  static const std::vector<Column<R>> body = {
      {"ay_limit", "m/s^2",
       "the first fold: the largest steady-state ay on the branch from ay = 0 (for a curve that ends at a physical "
       "limit before any fold, its last point); empty otherwise",
       ColumnType::optional_number, [](const R& r) { return limit(r, &SteadyState::ay); }, nullptr,
       "largest steady-state a_y"},
      {"ax", "m/s^2", "the longitudinal acceleration held along the curve, at its limit too (--ax, --at-ax); 0 at steady state",
       ColumnType::optional_number, [](const R& r) { return r.metrics->manoeuvre.ax; }},
      CORNERING_LIMIT(u, "m/s", "the state at the limit: u"),
      CORNERING_LIMIT(beta, "rad", "the state at the limit: beta"),
      CORNERING_LIMIT(delta, "rad", "the state at the limit: delta"),
      CORNERING_LIMIT(rho, "1/m", "the state at the limit: rho"),
      CORNERING_LIMIT(delta_minus_l_rho, "rad", "the state at the limit: delta - l rho"),
      CORNERING_LIMIT(Mz2, "N m", "the state at the limit: Mz2"),
      CORNERING_LIMIT(xi21, "-", "the state at the limit: xi21"),
      CORNERING_LIMIT(xi22, "-", "the state at the limit: xi22"),
      {"ay_stability_loss", "m/s^2",
       "where stable first turns 0 along the curve: the usable limit; empty if every point is stable",
       ColumnType::optional_number, [](const R& r) { return or_nan(r.metrics->ay_stability_loss); }, nullptr,
       "a_y where stability is lost"},
      {"understeer_gradient_0", "rad s^2/m", "K at ay = 0 along the manoeuvre", ColumnType::optional_number,
       [](const R& r) { return or_nan(r.metrics->understeer_gradient_0); }},
      {"understeer_gradient_0_deg_per_g", "deg/g", "K at ay = 0 along the manoeuvre, in deg/g",
       ColumnType::optional_number,
       [](const R& r) {
         const auto& K = r.metrics->understeer_gradient_0;
         return K ? degrees_per_g(*K, r.gravity) : NAN;
       }},
      {"speed_characteristic", "m/s", "where the steady-state yaw-rate gain at small steer peaks",
       ColumnType::optional_number, [](const R& r) { return or_nan(r.speeds->characteristic); }},
      {"yaw_rate_gain_peak", "1/s", "that peak", ColumnType::optional_number,
       [](const R& r) { return or_nan(r.speeds->yaw_rate_gain_peak); }},
      {"speed_critical", "m/s", "the lowest speed at which straight running is unstable", ColumnType::optional_number,
       [](const R& r) { return or_nan(r.speeds->critical); }},
      {"ax_traction", "m/s^2",
       "the traction limit at this speed: the largest ax in straight running (the quasi-steady model, --ax or "
       "--at-ax; empty otherwise)",
       ColumnType::optional_number, [](const R& r) { return or_nan(r.metrics->ax_traction); }},
      {"ax_braking", "m/s^2", "the braking limit at this speed: the most negative ax in straight running (likewise)",
       ColumnType::optional_number, [](const R& r) { return or_nan(r.metrics->ax_braking); }},
  };
#undef CORNERING_LIMIT
  // Per --at-ay value: the steady state there on the principal branch (empty beyond the limit).
  static auto state = [](const A& a, double SteadyState::*member) { return a.at->point.state.*member; };
  // clang-format off
#define CORNERING_AT(member, unit, meaning) \
  Column<A>{#member, unit, meaning, ColumnType::optional_number, [](const A& a) { return state(a, &SteadyState::member); }}
  // clang-format on
  static const std::vector<Column<A>> at_columns = {
      {"understeer_gradient", "rad s^2/m", "K at ay = A", ColumnType::optional_number,
       [](const A& a) { return or_nan(a.at->point.understeer_gradient); }},
      {"understeer_gradient_deg_per_g", "deg/g", "K at ay = A, in deg/g", ColumnType::optional_number,
       [](const A& a) {
         const auto& K = a.at->point.understeer_gradient;
         return K ? degrees_per_g(*K, a.gravity) : NAN;
       }},
      CORNERING_AT(delta, "rad", "delta at ay = A"),
      CORNERING_AT(delta_minus_l_rho, "rad", "delta - l rho at ay = A"),
      CORNERING_AT(beta, "rad", "beta at ay = A"),
      CORNERING_AT(u, "m/s", "u at ay = A"),
      CORNERING_AT(Mz2, "N m", "Mz2 at ay = A"),
      CORNERING_AT(xi21, "-", "xi21 at ay = A"),
      CORNERING_AT(xi22, "-", "xi22 at ay = A"),
      {"yaw_rate_gain", "1/s", "r / delta at ay = A", ColumnType::optional_number,
       [](const A& a) { return or_nan(a.at->yaw_rate_gain); }},
      {"sideslip_gain", "rad s^2/m", "beta / ay at ay = A", ColumnType::optional_number,
       [](const A& a) { return or_nan(a.at->sideslip_gain); }},
      {"stable", "", "1 if the steady state at ay = A is stable, else 0", ColumnType::optional_number,
       [](const A& a) { return a.at->point.state.stable ? 1.0 : 0.0; }},
  };
#undef CORNERING_AT
  static const std::vector<Column<R>> tail = {
      {"stop", "", "why the curve ended", ColumnType::text, nullptr,
       [](const R& r) { return to_string(r.metrics->stop); }},
      {"complete", "",
       "1 if the curve ended normally (a bound, the end ay, a physical limit), 0 at a numerical failure",
       ColumnType::optional_number, [](const R& r) { return r.metrics->complete ? 1.0 : 0.0; }},
      {"limit", "", "what ay_limit is: fold, physical limit or empty", ColumnType::text, nullptr,
       [](const R& r) { return std::string_view(r.metrics->limit_kind); }},
      {"stop_message", "", "the stop in words (which wheel lifts, which bound)", ColumnType::text, nullptr,
       [](const R& r) { return std::string_view(r.metrics->stop_message); }},
  };
  static const Table<A> at_ay = Table<A>("metrics at an ay").add(at_columns);
  Table<R> table("metrics row");
  table.add(head).keys().add(body);
  for (std::size_t i = 0; i < at_labels.size(); ++i) {
    table.add(
        at_ay,
        [](const R& r, std::size_t k) -> const A* {
          return k < r.at.size() && r.at[k].at->solved ? &r.at[k] : nullptr;
        },
        i, "_at_" + at_labels[i]);
  }
  table.add(tail);
  return table;
}

const std::vector<const ColumnTable*>& result_tables() {
  static const Table<MetricsRow> metrics = metrics_table({""});
  // In the order find_column searches them: a name's first table gives its meaning.
  static const std::vector<const ColumnTable*> tables = {
      &curve_table(), &map_table(),           &simulation_table(),    &metrics,
      &tyre_table(),  &curve_summary_table(), &solve_failure_table(), &ymd_table(), &ymd_metrics_table(), &gg_table(), &gg_metrics_table(),
  };
  return tables;
}

const ColumnInfo* find_column(std::string_view name) {
  for (const ColumnTable* t : result_tables()) {
    if (const ColumnInfo* c = t->find(name)) return c;
  }
  return nullptr;
}

}  // namespace cornering
