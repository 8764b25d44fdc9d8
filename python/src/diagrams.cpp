// The diagrams of the later commands: ymd (apps/ymd.cpp) and gg
// (apps/gg.cpp), each the library calls of its command with the same
// defaults and checks, run without the GIL (run_released) and returned with
// the columns of the command's CSV and of its --metrics CSV.
#include "bindings.hpp"
#include "column_arrays.hpp"
#include "released.hpp"

#include <cornering/gg/gg.hpp>
#include <cornering/io/csv.hpp>
#include <cornering/io/text.hpp>
#include <cornering/ymd/ymd.hpp>

#include <pybind11/stl.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace cornering::python {

namespace {

/// `text` (part of the grid item `item`) as a finite number, read as the
/// command line reads it (strtod, the whole text; apps/cli/options.cpp's
/// list_number).
double grid_number(const char* keyword, const std::string& item, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double x = text.empty() || std::isspace(static_cast<unsigned char>(text[0])) ? 0.0 : std::strtod(begin, &end);
  if (end == nullptr || end == begin || end != begin + text.size() || !std::isfinite(x)) {
    throw OptionsError(std::string(keyword) + " " + printable_line(item) + ": expected a number or A:B:N");
  }
  return x;
}

/// The values of a grid keyword, as the command line's grid_values makes
/// those of a grid option (map, ymd, gg --speed): each of `items` a
/// comma-separated list whose items are numbers or A:B:N (N values from A to
/// B, both included), every value times `scale`. Throws OptionsError naming
/// the keyword.
std::vector<double> grid_values(const std::vector<std::string>& items, const char* keyword, double scale) {
  std::vector<std::string> split;  // the option's delimiter(','), as CLI11 splits it
  for (const std::string& given : items) {
    for (std::size_t begin = 0;;) {
      const std::size_t comma = given.find(',', begin);
      split.push_back(given.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
      if (comma == std::string::npos) break;
      begin = comma + 1;
    }
  }
  std::vector<double> values;
  for (const std::string& item : split) {
    const std::size_t c1 = item.find(':');
    if (c1 == std::string::npos) {
      values.push_back(grid_number(keyword, item, item) * scale);
      continue;
    }
    const std::size_t c2 = item.find(':', c1 + 1);
    if (c2 == std::string::npos || item.find(':', c2 + 1) != std::string::npos) {
      throw OptionsError(std::string(keyword) + " " + printable_line(item) + ": expected A:B:N (N values from A to B)");
    }
    const double a = grid_number(keyword, item, item.substr(0, c1));
    const double b = grid_number(keyword, item, item.substr(c1 + 1, c2 - c1 - 1));
    const double n = grid_number(keyword, item, item.substr(c2 + 1));
    if (!(n >= 1 && n <= 100000 && n == std::floor(n))) {
      throw OptionsError(std::string(keyword) + " " + printable_line(item) +
                         ": N must be a whole number from 1 to 100000");
    }
    if (n == 1 && a != b) {
      throw OptionsError(std::string(keyword) + " " + printable_line(item) + ": one value needs A = B");
    }
    const int count = static_cast<int>(n);
    // The command line's arithmetic, term for term: the same doubles.
    for (int k = 0; k < count; ++k) values.push_back((count == 1 ? a : a + (b - a) * k / (count - 1)) * scale);
  }
  if (values.size() > 100000) throw OptionsError(std::string(keyword) + ": at most 100000 values");
  return values;
}

/// One row of `table` as the columns of its CSV (the --metrics file's).
template <class Row>
py::list one_row(const Table<Row>& table, const Row& row, const RowContext& context) {
  ColumnArrays columns(table, {});
  columns.add(table, row, context);
  return columns.to_python();
}

// ---- ymd -------------------------------------------------------------------

py::dict ymd(const PyVehicle& v, const ModelChoices& choices, double speed, const std::vector<std::string>& beta_deg,
             const std::vector<std::string>& steer_deg, bool trim, int jobs) {
  YmdGrid grid;
  grid.speed = speed;
  grid.beta = grid_values(beta_deg, "beta_deg", radians_from_degrees(1.0));
  grid.delta = grid_values(steer_deg, "steer_deg", radians_from_degrees(1.0));
  if (grid.nodes() > 10'000'000) throw OptionsError("ymd: the grid has more than 10 million nodes");
  const ModelOptions options = model_options(choices);
  if (const std::string why = grid.invalid_reason(options.range); !why.empty()) throw OptionsError("ymd: " + why);
  const Model model(v.vehicle, options);
  YmdOptions yo;
  yo.trim = trim;
  // One builder made here, so that a model the diagram refuses (the
  // quasi-steady one) raises before any work.
  (void)YmdBuilder(model, yo);
  RowContext context;
  context.labels = model_labels(model);
  ColumnArrays rows(ymd_table(), {});
  struct YmdWork {
    YawMomentDiagram kept;  // every row, for the metrics
    std::optional<YmdMetrics> metrics;
  };
  const YmdWork work = run_released([&](const std::atomic<bool>& cancel) {
    YmdOptions o = yo;
    o.cancel = &cancel;
    YmdWork w;
    w.kept.grid = grid;
    struct LineResult {
      std::vector<YmdPoint> nodes, trim;
    };
    std::vector<LineResult> results(in_flight_limit(jobs));  // a ring, as parallel_for keeps so many in flight
    std::vector<std::unique_ptr<YmdBuilder>> builders(static_cast<std::size_t>(jobs > 0 ? jobs : default_jobs()));
    parallel_for(grid.delta.size(), jobs, [&](std::size_t j, int worker) {
      LineResult& r = results[j % results.size()];
      r.nodes.clear();
      r.trim.clear();
      if (cancel.load()) return;
      auto& b = builders[static_cast<std::size_t>(worker)];
      if (!b) b = std::make_unique<YmdBuilder>(model, o);
      b->line(grid, j, r.nodes, r.trim);
    }, [&](std::size_t j) {
      // As the CLI writes a line: its nodes (those attempted), then its trim points.
      LineResult& r = results[j % results.size()];
      for (const YmdPoint& p : r.nodes) {
        if (p.status != YmdStatus::interrupted) rows.add(ymd_table(), p, context);  // never attempted: no row
      }
      for (const YmdPoint& p : r.trim) rows.add(ymd_table(), p, context);
      w.kept.nodes.insert(w.kept.nodes.end(), r.nodes.begin(), r.nodes.end());
      w.kept.trim.insert(w.kept.trim.end(), r.trim.begin(), r.trim.end());
      r.nodes.clear();
      r.trim.clear();
    });
    if (cancel.load()) return w;
    w.kept.straight = YmdBuilder(model, o).straight(grid);  // a builder of its own, as the CLI's
    w.metrics = ymd_metrics(w.kept);
    w.kept = YawMomentDiagram{};
    return w;
  });
  py::dict out;
  out["columns"] = rows.to_python();
  out["dropped"] = rows.dropped();
  out["metrics"] = work.metrics ? py::object(one_row(ymd_metrics_table(), *work.metrics, context)) : py::none();
  return out;
}

// ---- gg --------------------------------------------------------------------

py::dict gg(const PyVehicle& v, const ModelChoices& choices, const std::vector<std::string>& speed_items,
            int directions, int jobs) {
  const ModelOptions options = model_options(choices, /*longitudinal=*/true);  // as the CLI's run_gg
  const std::vector<double> speeds = grid_values(speed_items, "speed", 1.0);
  if (speeds.empty()) throw OptionsError("gg: give speed=U or a list of speeds");
  if (speeds.size() > 1000) throw OptionsError("speed: at most 1000 speeds");
  for (double u : speeds) {
    if (!std::isfinite(u) || u <= 0.0 || u > options.range.max_speed) {
      throw OptionsError("speed=" + format_double(u) + ": expected a speed in (0, " +
                         format_short(options.range.max_speed) + "] m/s");
    }
  }
  if (directions < 2 || directions > 100000) {
    throw OptionsError("directions=" + std::to_string(directions) + ": expected a whole number in [2, 100000]");
  }
  const Model model(v.vehicle, options);
  GgOptions go;
  go.directions = directions;
  if (const std::string why = go.invalid_reason(); !why.empty()) throw OptionsError("gg: " + why);
  RowContext context;
  context.labels = model_labels(model);
  ColumnArrays rows(gg_table(), {});
  ColumnArrays metrics(gg_metrics_table(), {});
  std::size_t not_converged = 0;
  run_released([&](const std::atomic<bool>& cancel) {
    GgOptions o = go;
    o.cancel = &cancel;
    o.continuation.cancel = &cancel;
    std::vector<GgEnvelope> results(speeds.size());
    // The library checks the model (the quasi-steady one, a vehicle with
    // [brakes]) and raises OptionsError with its message, from here.
    parallel_for(speeds.size(), jobs, [&](std::size_t k, int) {
      if (cancel.load()) return;
      results[k] = gg_envelope(model, speeds[k], o);
    });
    if (cancel.load()) return false;
    for (const GgEnvelope& e : results) {
      if (e.points.empty()) continue;  // not started (interrupted)
      metrics.add(gg_metrics_table(), gg_metrics(e), context);
      for (const GgPoint& p : e.points) {
        if (p.end == GgEnd::interrupted && !p.found()) continue;  // as the CLI: not a result
        not_converged += p.end == GgEnd::not_converged;
        rows.add(gg_table(), p, context);
      }
    }
    return true;
  });
  py::dict out;
  out["columns"] = rows.to_python();
  out["dropped"] = rows.dropped();
  out["metrics"] = metrics.to_python();
  out["complete"] = not_converged == 0;
  return out;
}

}  // namespace

void bind_diagrams(py::module_& m) {
  m.def("ymd", &ymd, py::arg("vehicle"), py::arg("model"), py::arg("speed"), py::arg("beta_deg"),
        py::arg("steer_deg"), py::arg("trim"), py::arg("jobs"));
  m.def("gg", &gg, py::arg("vehicle"), py::arg("model"), py::arg("speed"), py::arg("directions"), py::arg("jobs"));
}

}  // namespace cornering::python
