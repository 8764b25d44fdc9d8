// The result types of the tool, each described once as a table (table.hpp):
// its columns, one line each in src/io/columns.cpp, and which other tables
// it is made of. CsvWriter (csv.hpp) and write_row (json.hpp) write any of
// them; find_column gives the plots their units and labels.
//
// A new column of an existing result type is one line in its column list in
// src/io/columns.cpp. A new result type is a row type here, a table in
// src/io/columns.cpp (listed in result_tables()), and the command that
// produces the rows.
#pragma once

#include "cornering/continuation/continuation.hpp"
#include "cornering/continuation/metrics.hpp"
#include "cornering/dynamics/simulation.hpp"
#include "cornering/gg/gg.hpp"
#include "cornering/io/table.hpp"
#include "cornering/map/map.hpp"
#include "cornering/steady_state/steady_state.hpp"
#include "cornering/tyres/tyre.hpp"
#include "cornering/ymd/ymd.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace cornering {

// ---- The column lists: one line per column -------------------------------

/// The columns of a steady state, in order: those of `cornering solve`.
const std::vector<Column<SteadyState>>& steady_state_columns();
/// The columns a curve adds after a point's state (understeer_gradient, point).
const std::vector<Column<CurvePoint>>& curve_point_columns();
/// The columns a map row starts with (kind, plane, i, j, branch, x, y, status).
const std::vector<Column<MapPoint>>& map_point_columns();
/// The slopes of the handling surface at a map row (K_speed ... dH_drho).
const std::vector<Column<MapPoint>>& map_slope_columns();
/// The columns of a simulated run's time history (`cornering simulate`).
const std::vector<Column<SimulationSample>>& simulation_columns();

// ---- The rows the tables read --------------------------------------------

/// A row of a curves CSV: a point of curve `curve`.
struct CurveRow {
  int curve = 0;
  const CurvePoint* point = nullptr;
};

/// A curve as a whole (the curve objects of `sweep --format json`).
struct CurveSummary {
  int curve = 0;
  const Curve* traced = nullptr;
};

/// The metrics at one --at-ay value, with the car's gravity (for deg/g).
struct MetricsAtAyRow {
  const MetricsAtAy* at = nullptr;
  double gravity = 9.81;
};

/// A row of a metrics table (`cornering metrics`): the metrics of curve
/// `curve` and the car's own speeds.
struct MetricsRow {
  MetricsRow(long long curve, const CurveMetrics& metrics, const CarSpeeds& speeds, double gravity);
  long long curve;
  const CurveMetrics* metrics;
  const CarSpeeds* speeds;
  double gravity;
  std::vector<MetricsAtAyRow> at;  ///< one per --at-ay value
};

/// A steady state that `cornering solve` was asked for and did not give.
struct SolveFailure {
  Manoeuvre manoeuvre;
  double ay = 0.0;
  std::string message;
};

// ---- The result types ----------------------------------------------------

/// A steady state: steady_state_columns().
const Table<SteadyState>& steady_state_table();
/// A row of `cornering solve`: the steady state, then the varied keys.
const Table<SteadyState>& solve_table();
/// A requested steady state that did not solve (solve's JSON "failures"):
/// manoeuvre, held, ay, message, the varied keys.
const Table<SolveFailure>& solve_failure_table();
/// A point of a curve: its steady state, then curve_point_columns() (the
/// point objects of `sweep --format json`).
const Table<CurvePoint>& curve_point_table();
/// A row of `cornering sweep` and `paper`: curve, the point (state and
/// curve-point columns), vehicle, differential, tyre, the varied keys.
const Table<CurveRow>& curve_table();
/// A curve's own members in `sweep --format json`: curve, manoeuvre, held,
/// vehicle, differential, tyre, the varied keys, stop, stop_message,
/// complete (then the command writes its "points").
const Table<CurveSummary>& curve_summary_table();
/// A row of `cornering map`: map_point_columns(), the steady state (empty
/// where the node has none; JSON: an object "state", or null), the slopes,
/// JSON "message" where there is no steady state, CSV vehicle, differential,
/// tyre.
const Table<MapPoint>& map_table();
/// A row of `cornering ymd`: kind, i, j, beta, delta, u, the balanced state
/// (ay, rho, spins, Mz2, forces, loads, torques; empty where the node has
/// none), N, Cn, dN_dbeta, dN_ddelta, status, message, CSV vehicle,
/// differential, tyre.
const Table<YmdPoint>& ymd_table();
/// A row of `cornering ymd --metrics`: the diagram's numbers (YmdMetrics).
const Table<YmdMetrics>& ymd_metrics_table();
/// A row of `cornering gg`: speed, theta, ay, ax, r, end, message, the
/// quasi-steady state at the envelope (empty where the ray found none),
/// CSV vehicle, differential, tyre.
const Table<GgPoint>& gg_table();
/// A row of `cornering gg --metrics`: the envelope's numbers (GgMetrics).
const Table<GgMetrics>& gg_metrics_table();
/// A sample of `cornering simulate`: simulation_columns().
const Table<SimulationSample>& simulation_table();
/// An evaluation of `cornering tyre`: Fz, kappa, alpha, gamma, Vx, Fx, Fy, Mz, tyre_limit.
const Table<TyreEvaluation>& tyre_table();
/// A row of `cornering metrics`: curve, manoeuvre, held, the varied keys,
/// the limit, the car's speeds, per --at-ay value A (as typed in
/// `at_labels`) the columns *_at_A, then stop, complete, limit, stop_message.
Table<MetricsRow> metrics_table(const std::vector<std::string>& at_labels);

/// Every result table, each once (the metrics with the suffix "_at_"), for
/// find_column.
const std::vector<const ColumnTable*>& result_tables();

/// The unit, meaning and axis label of a column of any result table, by name
/// (the first table that has it; "delta_at_4" is found as the metrics'
/// "delta_at_"); nullptr if no column has that name.
const ColumnInfo* find_column(std::string_view name);

}  // namespace cornering
