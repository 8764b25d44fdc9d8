// The output columns (see columns.hpp): one line per column.
#include "cornering/columns.hpp"

#include <cmath>

namespace cornering {

namespace {

using S = SteadyState;
using P = CurvePoint;

/// A numeric column from a member.
#define CORNERING_NUMBER(member, unit, meaning) \
  Column<S> { #member, unit, meaning, ColumnType::number, [](const S& s) { return s.member; } }

}  // namespace

const std::vector<Column<SteadyState>>& steady_state_columns() {
  static const std::vector<Column<S>> columns = {
      {"manoeuvre", "", "what is held: speed, steer or radius", ColumnType::text, nullptr,
       [](const S& s) { return to_string(s.manoeuvre.kind); }},
      {"held", "m/s, rad or m", "the held value: u [m/s], delta [rad] or R [m]", ColumnType::number,
       [](const S& s) { return s.manoeuvre.held; }},
      CORNERING_NUMBER(ay, "m/s^2", "lateral acceleration u^2 / R"),
      CORNERING_NUMBER(u, "m/s", "forward speed"),
      CORNERING_NUMBER(beta, "rad", "sideslip angle of the centre of mass, v / u"),
      CORNERING_NUMBER(rho, "1/m", "path curvature 1 / R"),
      CORNERING_NUMBER(delta, "rad", "front steer angle"),
      CORNERING_NUMBER(delta_minus_l_rho, "rad", "handling-diagram ordinate delta - l / R = alpha1 - alpha2, eq. (31)"),
      CORNERING_NUMBER(alpha1, "rad", "front axle slip angle, eq. (9)"),
      CORNERING_NUMBER(alpha2, "rad", "rear axle slip angle, eq. (9)"),
      CORNERING_NUMBER(xi21, "-", "rear left wheel spin omega R2 / u - 1, eq. (7)"),
      CORNERING_NUMBER(xi22, "-", "rear right wheel spin omega R2 / u - 1, eq. (7)"),
      CORNERING_NUMBER(Mz2, "N m", "yaw moment of the rear longitudinal forces, eq. (4)"),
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
      {"tyre_limit", "", "the first tyre-file limit a wheel is outside of, e.g. KPUMAX@21 (forces extrapolated); empty within them",
       ColumnType::text, nullptr, [](const S& s) { return s.tyre_limit; }},
      {"stable", "", "1 if the steady state is asymptotically stable (steer and drive torque held)", ColumnType::flag,
       [](const S& s) { return s.stable ? 1.0 : 0.0; }},
      {"eig_max_re", "1/s", "largest real part of the eigenvalues of the equations of motion", ColumnType::optional_number,
       [](const S& s) { return s.eig_max_re; }},
      {"wn", "rad/s", "natural frequency of the lateral (sideslip-yaw) pair; empty where it is real",
       ColumnType::optional_number, [](const S& s) { return s.wn; }},
      {"zeta", "-", "damping ratio of the lateral pair; empty where it is real", ColumnType::optional_number,
       [](const S& s) { return s.zeta; }},
  };
  return columns;
}

#undef CORNERING_NUMBER

const std::vector<Column<CurvePoint>>& curve_point_columns() {
  static const std::vector<Column<P>> columns = {
      {"understeer_gradient", "rad s^2/m",
       "K = d(delta - l rho)/d ay along the manoeuvre, eq. (34); empty at a fold", ColumnType::optional_number,
       [](const P& p) { return p.understeer_gradient ? *p.understeer_gradient : NAN; }},
      {"point", "",
       "start, regular, fold, stability (a change of stable), stick or slip (a limited-slip clutch locks or lets go) "
       "or end",
       ColumnType::text, nullptr, [](const P& p) { return to_string(p.kind); }},
  };
  return columns;
}

const std::vector<Column<SimulationSample>>& simulation_columns() {
  using R = SimulationSample;
#define CORNERING_SAMPLE(member, unit, meaning) \
  Column<R> { #member, unit, meaning, ColumnType::number, [](const R& s) { return s.member; } }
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

std::vector<std::string_view> steady_state_column_names() {
  std::vector<std::string_view> names;
  for (const Column<S>& c : steady_state_columns()) names.push_back(c.name);
  return names;
}

std::vector<std::string_view> curve_columns() {
  std::vector<std::string_view> names = {"curve"};
  for (const Column<S>& c : steady_state_columns()) names.push_back(c.name);
  for (const Column<P>& c : curve_point_columns()) names.push_back(c.name);
  for (std::string_view c : {"vehicle", "differential", "tyre"}) names.push_back(c);
  return names;
}

const ColumnInfo* find_column(std::string_view name) {
  static const std::vector<ColumnInfo> all = [] {
    std::vector<ColumnInfo> v = {{"curve", "", "the curve's number in the run"}};
    for (const Column<S>& c : steady_state_columns()) v.push_back({c.name, c.unit, c.meaning});
    for (const Column<P>& c : curve_point_columns()) v.push_back({c.name, c.unit, c.meaning});
    v.push_back({"vehicle", "", "the vehicle file's name"});
    v.push_back({"differential", "", "locked, open or limited-slip"});
    v.push_back({"tyre", "", "the tyre model (with a tyre property file's name)"});
    for (const Column<SimulationSample>& c : simulation_columns()) {
      bool known = false;
      for (const ColumnInfo& i : v) known = known || i.name == c.name;
      if (!known) v.push_back({c.name, c.unit, c.meaning});
    }
    return v;
  }();
  for (const ColumnInfo& c : all) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

}  // namespace cornering
