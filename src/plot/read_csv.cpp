// Reading a curves CSV (`cornering sweep`, `paper`) or a metrics CSV
// (`cornering metrics`) into a CurveTable (plot.hpp, read_curve_table): RFC
// 4180 fields, bounded sizes, one clear error naming the row or column.
#include "plot_detail.hpp"

#include "cornering/io/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

namespace cornering {

using namespace detail;

namespace {

[[noreturn]] void bad_input(const std::string& message) { throw PlotError(PlotError::Kind::bad_input, message); }

/// Refuses a table that already holds as many lines as one picture draws.
void check_room_for_one_more(const CurveTable& table, const char* what) {
  if (table.series.size() >= PlotLimits::max_curves) {
    bad_input("the CSV holds more than " + std::to_string(PlotLimits::max_curves) + " " + what +
              "; one picture draws at most that many");
  }
}

/// The fields of one CSV line (RFC 4180: a field may be double-quoted, with
/// "" for a quote inside). False if a quoted field is not closed.
bool split_fields(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  std::size_t i = 0;
  for (;;) {
    field.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      for (;;) {
        if (i >= line.size()) return false;
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += line[i++];
      }
      if (i < line.size() && line[i] != ',') return false;
    } else {
      const std::size_t comma = line.find(',', i);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      field.assign(line.substr(i, end - i));
      i = end;
    }
    fields.push_back(field);
    if (i >= line.size()) return true;
    ++i;  // the comma
    if (i == line.size()) {
      fields.emplace_back();
      return true;
    }
  }
}

/// The next line of `text` from `at`, without its LF or CRLF.
bool next_line(std::string_view text, std::size_t& at, std::string_view& line) {
  if (at >= text.size()) return false;
  const std::size_t nl = text.find('\n', at);
  const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
  line = text.substr(at, end - at);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  at = nl == std::string_view::npos ? text.size() : nl + 1;
  return true;
}

bool parse_double(const std::string& text, double& x) {
  if (text.empty()) return false;
  char* end = nullptr;
  x = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(x);
}

/// A curve id: an integer, exactly representable (a double like 1e300 cast
/// to an integer type is undefined behaviour).
bool parse_curve_id(const std::string& text, long long& id) {
  double x = 0.0;
  if (!parse_double(text, x) || x != std::floor(x) || !(std::abs(x) < 9007199254740992.0)) return false;  // |id| < 2^53: exact
  id = static_cast<long long>(x);
  return true;
}

/// The rows of a CSV after its header, each checked to have the header's width.
class CsvRows {
 public:
  CsvRows(std::string_view text, std::size_t at, std::size_t width) : text_(text), at_(at), width_(width) {}
  /// The next non-empty row into `f`; false at the end.
  bool next(std::vector<std::string>& f) {
    std::string_view line;
    while (next_line(text_, at_, line)) {
      ++row_;
      if (line.empty()) continue;
      if (!split_fields(line, f)) bad_input("CSV row " + std::to_string(row_) + " has a quoted field that is not closed");
      if (f.size() != width_) {
        bad_input("CSV row " + std::to_string(row_) + " has " + std::to_string(f.size()) + " fields, the header " +
                  std::to_string(width_));
      }
      return true;
    }
    return false;
  }
  std::size_t row() const { return row_; }

 private:
  std::string_view text_;
  std::size_t at_;
  std::size_t width_;
  std::size_t row_ = 1;
};

double number_or_nan(const std::string& text) {
  double x = 0.0;
  return parse_double(text, x) ? x : std::nan("");
}

/// Where a metrics CSV's varied keys are: between `held` and `ay_limit`.
std::vector<int> metrics_keys(const std::vector<std::string>& header) {
  std::vector<int> keys;
  const auto held = std::find(header.begin(), header.end(), "held");
  const auto limit = std::find(header.begin(), header.end(), "ay_limit");
  if (held == header.end() || limit <= held) return keys;
  for (auto it = held + 1; it != limit; ++it) keys.push_back(static_cast<int>(it - header.begin()));
  return keys;
}

/// A metrics CSV: one line per manoeuvre (and value of the other varied
/// keys), the metric `y_option` against the varied key `x_option`, each
/// point marked.
CurveTable read_metrics_table(const std::vector<std::string>& header, CsvRows rows, const std::string& y_option,
                              const std::string& x_option) {
  auto column = [&](const std::string& name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const std::vector<int> keys = metrics_keys(header);
  std::string key_list;
  for (int k : keys) key_list += (key_list.empty() ? "" : ", ") + printable_line(header[k]);
  if (key_list.empty()) key_list = "none: vary a key with --vary";
  const Axis x = axis_of(x_option), y = axis_of(y_option);
  const int c_x = column(x.column), c_y = column(y.column);
  if (c_x < 0) {
    bad_input("a metrics CSV is drawn against a varied key: --x KEY (no column \"" + printable_line(x.column) +
              "\"; its varied keys: " + key_list + ")");
  }
  if (c_y < 0) {
    bad_input("the metrics CSV has no column \"" + printable_line(y.column) +
              "\"; --y names a metric such as ay_limit, ay_stability_loss or understeer_gradient_0_deg_per_g");
  }
  const int c_man = column("manoeuvre"), c_held = column("held");
  CurveTable table = table_with_axes(x, y);
  table.metrics = true;
  std::map<std::string, std::size_t> index_of;  // manoeuvre, held and the other keys -> series
  std::vector<std::string> f;
  while (rows.next(f)) {
    double xv = 0.0, yv = 0.0;
    std::string group, name;
    double held = 0.0;
    if (c_man >= 0 && c_held >= 0 && parse_double(f[c_held], held)) name = held_label(f[c_man], held);
    if (name.empty()) name = "all curves";
    group = name;
    for (int k : keys) {
      if (k == c_x) continue;
      group += "\n" + f[k];
      name += ", " + header[k] + " = " + f[k];
    }
    auto found = index_of.find(group);
    if (found == index_of.end()) {
      check_room_for_one_more(table, "lines");
      PlotSeries s;
      s.id = static_cast<long long>(table.series.size());
      s.name = bounded_title(name);
      s.marked = true;
      found = index_of.emplace(group, table.series.size()).first;
      table.series.push_back(std::move(s));
    }
    if (!parse_double(f[c_x], xv) || !parse_double(f[c_y], yv)) continue;  // e.g. no fold: no ay_limit
    table.series[found->second].points.emplace_back(xv * x.scale, yv * y.scale);
  }
  if (table.series.empty()) bad_input("the CSV holds no curve");
  std::size_t numbers = 0;
  for (PlotSeries& s : table.series) {
    std::stable_sort(s.points.begin(), s.points.end());
    numbers += s.points.size();
  }
  if (numbers == 0) bad_input("the column \"" + printable_line(y.column) + "\" holds no number to draw");
  name_curves(table);
  return table;
}

}  // namespace

CurveTable read_curve_table(std::string_view text, const std::string& y_option, const std::string& x_option) {
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.remove_prefix(3);  // UTF-8 byte-order mark
  std::size_t at = 0;
  std::string_view line;
  if (!next_line(text, at, line) || line.empty()) bad_input("the CSV is empty");
  if (line.size() > PlotLimits::max_header_bytes) {
    bad_input("the CSV header is " + std::to_string(line.size()) + " bytes long; a curves CSV has at most " +
              std::to_string(PlotLimits::max_header_bytes));
  }
  std::vector<std::string> header;
  if (!split_fields(line, header)) bad_input("the CSV header has a quoted field that is not closed");
  if (header.size() > PlotLimits::max_columns) {
    bad_input("the CSV header has " + std::to_string(header.size()) + " columns; a curves CSV has at most " +
              std::to_string(PlotLimits::max_columns));
  }
  auto column = [&](const std::string& name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  CsvRows rows(text, at, header.size());
  if (column("ay") < 0 && column("point") < 0 && column("ay_limit") >= 0) {
    return read_metrics_table(header, rows, y_option, x_option);
  }
  const Axis y = axis_of(y_option), x = axis_of(x_option);
  CurveTable table = table_with_axes(x, y);
  const int c_curve = column("curve"), c_x = column(x.column), c_y = column(y.column);
  for (const auto& [index, name] : {std::pair<int, std::string>{c_curve, "curve"}, {c_x, x.column}, {c_y, y.column}}) {
    if (index < 0) {
      bad_input("the CSV has no column \"" + printable_line(name) +
                "\"; plot reads the curves of `cornering sweep` or `paper`, or a `cornering metrics` table");
    }
  }
  const int c_y2 = y.second.empty() ? -1 : column(y.second);
  const int c_point = column("point"), c_man = column("manoeuvre"), c_held = column("held"), c_tyre = column("tyre");
  const int c_vehicle = column("vehicle"), c_differential = column("differential"), c_stable = column("stable");
  const int c_ay = column("ay");
  // Study columns: whatever follows `point`, but the model's labels.
  std::vector<int> c_study;
  if (c_point >= 0) {
    for (int i = c_point + 1; i < static_cast<int>(header.size()); ++i) {
      if (i != c_tyre && i != c_vehicle && i != c_differential) c_study.push_back(i);
    }
  }
  std::vector<std::string> study_keys;
  for (int c : c_study) study_keys.push_back(header[c]);

  std::map<long long, std::size_t> index_of;  // curve id -> position in table.series
  // Per curve: the varied keys' values, manoeuvre and held value (for the
  // colour gradient), the second column (xi22), and the ay of largest size
  // (which side is inner).
  std::vector<std::vector<double>> study_values;
  std::vector<std::string> manoeuvres;
  std::vector<double> held_values, widest_ay;
  std::vector<std::vector<std::pair<double, double>>> second;
  std::vector<bool> two_lines;
  std::vector<std::string> f;
  while (rows.next(f)) {
    long long id = 0;
    double xv = 0, value = 0;
    if (!parse_curve_id(f[c_curve], id) || !parse_double(f[c_x], xv)) {
      bad_input("CSV row " + std::to_string(rows.row()) + ": curve must be an integer and " +
                printable_line(x.column) + " a number");
    }
    xv *= x.scale;
    auto found = index_of.find(id);
    if (found == index_of.end()) {
      check_room_for_one_more(table, "curves");
      PlotSeries s;
      s.id = id;
      double held = 0;
      if (c_man >= 0 && c_held >= 0 && parse_double(f[c_held], held)) s.name = held_label(f[c_man], held);
      if (s.name.empty()) s.name = "curve " + std::to_string(id);
      std::vector<double> values;
      for (int c : c_study) {
        values.push_back(number_or_nan(f[c]));
        if (s.name.size() <= PlotLimits::max_title_chars) s.name += ", " + header[c] + " = " + f[c];
      }
      s.name = bounded_title(s.name);
      if (c_tyre >= 0) {
        s.tyre = f[c_tyre].substr(0, 64);
        s.dashed = s.tyre.rfind("linear", 0) == 0;
      }
      if (c_vehicle >= 0) s.vehicle = f[c_vehicle].substr(0, 64);
      if (c_differential >= 0) s.differential = f[c_differential].substr(0, 64);
      study_values.push_back(std::move(values));
      manoeuvres.push_back(c_man >= 0 ? f[c_man].substr(0, 64) : std::string());
      held_values.push_back(c_held >= 0 ? number_or_nan(f[c_held]) : std::nan(""));
      widest_ay.push_back(0.0);
      second.emplace_back();
      two_lines.push_back(false);
      found = index_of.emplace(id, table.series.size()).first;
      table.series.push_back(std::move(s));
    }
    const std::size_t k = found->second;
    PlotSeries& s = table.series[k];
    const bool fold = c_point >= 0 && f[c_point] == "fold";
    if (fold && !std::isfinite(s.fold_x)) s.fold_x = xv;
    if (!parse_double(f[c_y], value) || !std::isfinite(value * y.scale)) {  // e.g. the understeer gradient at a fold
      if (fold && s.before_fold == 0) s.before_fold = s.points.size();
      continue;
    }
    value *= y.scale;
    double value2 = value;
    if (c_y2 >= 0 && parse_double(f[c_y2], value2) && std::isfinite(value2 * y.scale)) {
      value2 *= y.scale;
      if (value2 != value) two_lines[k] = true;
    } else {
      value2 = value;
    }
    double ay = 0.0;
    if (c_ay >= 0 && parse_double(f[c_ay], ay) && std::abs(ay) > std::abs(widest_ay[k])) widest_ay[k] = ay;
    s.points.emplace_back(xv, value);
    second[k].emplace_back(xv, value2);
    const std::string point = c_point >= 0 ? f[c_point] : std::string();
    // A located stability point is the boundary itself: it ends the run it
    // closes, so that the other kind starts exactly there.
    const bool boundary = point == "stability" && !s.stable.empty();
    s.stable.push_back(boundary ? s.stable.back() : c_stable < 0 || f[c_stable] != "0");
    for (const double v : value2 != value ? std::vector<double>{value, value2} : std::vector<double>{value}) {
      if (point == "stick" || point == "slip") table.switches.emplace_back(xv, v);
      if (point == "stability") table.stability.emplace_back(xv, v);
      if (fold) table.folds.emplace_back(xv, v);
    }
    if (fold && s.before_fold == 0) s.before_fold = s.points.size();
  }
  if (table.series.empty()) bad_input("the CSV holds no curve");
  std::size_t numbers = 0;
  for (const PlotSeries& s : table.series) numbers += s.points.size();
  if (numbers == 0) bad_input("the column \"" + printable_line(y.column) + "\" holds no number to draw");
  choose_colour_key(table, study_keys, study_values, manoeuvres, held_values);
  // --y xi: both rear wheels where they differ (open, limited-slip), one line where they do not (locked).
  if (std::find(two_lines.begin(), two_lines.end(), true) != two_lines.end()) {
    if (table.series.size() * 2 > PlotLimits::max_curves) {
      bad_input("the CSV holds more than " + std::to_string(PlotLimits::max_curves / 2) +
                " curves with two rear wheels; one picture draws at most that many");
    }
    std::vector<PlotSeries> both;
    for (std::size_t k = 0; k < table.series.size(); ++k) {
      PlotSeries& s = table.series[k];
      if (!two_lines[k]) {
        both.push_back(std::move(s));
        continue;
      }
      // In a left turn (ay > 0) the left wheel (21) is the inner one.
      const bool left_inner = widest_ay[k] >= 0.0;
      PlotSeries other = s;
      other.points = std::move(second[k]);
      s.wheel = left_inner ? "inner" : "outer";
      other.wheel = left_inner ? "outer" : "inner";
      both.push_back(std::move(s));
      both.push_back(std::move(other));
    }
    table.series = std::move(both);
    table.y_label = "rear wheel spin ξ_{21}, ξ_{22} [-]";
  }
  name_curves(table);
  return table;
}

namespace {

/// The header of a CSV (after a byte-order mark), or empty.
std::vector<std::string> csv_header(std::string_view& text, std::size_t& at) {
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.remove_prefix(3);
  at = 0;
  std::string_view line;
  std::vector<std::string> header;
  if (!next_line(text, at, line) || line.empty() || line.size() > PlotLimits::max_header_bytes) return header;
  if (!split_fields(line, header) || header.size() > PlotLimits::max_columns) header.clear();
  return header;
}

/// The index of column `name` of `header`; bad_input naming it and what the CSV should be otherwise.
int required_column(const std::vector<std::string>& header, const char* name, const char* what) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) bad_input(std::string("the CSV has no column \"") + name + "\"; " + what);
  return static_cast<int>(it - header.begin());
}

}  // namespace

bool is_ymd_csv(std::string_view text) {
  std::size_t at = 0;
  const std::vector<std::string> header = csv_header(text, at);
  auto has = [&](const char* name) { return std::find(header.begin(), header.end(), name) != header.end(); };
  return has("kind") && has("Cn") && has("beta") && has("delta") && has("ay");
}

YmdPanel read_ymd_panel(std::string_view text, const std::string& title) {
  std::size_t at = 0;
  const std::vector<std::string> header = csv_header(text, at);
  if (header.empty()) bad_input("the CSV is empty or its header cannot be read");
  auto column = [&](const char* name) { return required_column(header, name, "a yaw moment diagram is `cornering ymd`'s CSV"); };
  const int c_kind = column("kind"), c_beta = column("beta"), c_delta = column("delta"), c_ay = column("ay"),
            c_cn = column("Cn"), c_status = column("status"), c_vehicle = column("vehicle"),
            c_diff = column("differential"), c_tyre = column("tyre"), c_u = column("u");
  YmdPanel panel;
  panel.gravity = kStandardG;
  CsvRows rows(text, at, header.size());
  std::vector<std::string> f;
  std::string car;
  double u = NAN;
  while (rows.next(f)) {
    if (panel.rows.size() >= 4'000'000) bad_input("the CSV holds more than 4000000 rows; one picture draws at most that many");
    YmdPanelRow r;
    if (f[c_kind] != "node" && f[c_kind] != "trim") {
      bad_input("CSV row " + std::to_string(rows.row()) + ": kind must be node or trim");
    }
    r.trim = f[c_kind] == "trim";
    if (!parse_double(f[c_beta], r.beta) || !parse_double(f[c_delta], r.delta)) {
      bad_input("CSV row " + std::to_string(rows.row()) + ": beta and delta must be numbers");
    }
    r.solved = f[c_status] == "solved";
    if (r.solved && (!parse_double(f[c_ay], r.ay) || !parse_double(f[c_cn], r.Cn))) {
      bad_input("CSV row " + std::to_string(rows.row()) + ": a solved row needs ay and Cn");
    }
    if (car.empty()) car = f[c_vehicle] + ", " + f[c_diff] + " differential, " + f[c_tyre] + " tyres";
    if (!std::isfinite(u)) u = number_or_nan(f[c_u]);
    panel.rows.push_back(r);
  }
  if (panel.rows.empty()) bad_input("the CSV holds no row");
  panel.title = !title.empty() ? title : "u = " + format_short(u, 6) + " m/s: " + car;
  return panel;
}

bool is_gg_csv(std::string_view text) {
  std::size_t at = 0;
  const std::vector<std::string> header = csv_header(text, at);
  auto has = [&](const char* name) { return std::find(header.begin(), header.end(), name) != header.end(); };
  return has("speed") && has("theta") && has("ay") && has("ax") && has("r") && has("end");
}

GgPanel read_gg_panel(std::string_view text, const std::string& label) {
  std::size_t at = 0;
  const std::vector<std::string> header = csv_header(text, at);
  if (header.empty()) bad_input("the CSV is empty or its header cannot be read");
  auto column = [&](const char* name) { return required_column(header, name, "a g-g envelope is `cornering gg`'s CSV"); };
  const int c_speed = column("speed"), c_ay = column("ay"), c_ax = column("ax"), c_diff = column("differential"),
            c_end = column("end");
  GgPanel panel;
  CsvRows rows(text, at, header.size());
  std::vector<std::string> f;
  while (rows.next(f)) {
    double u = 0.0;
    if (!parse_double(f[c_speed], u)) bad_input("CSV row " + std::to_string(rows.row()) + ": speed must be a number");
    if (panel.curves.empty() || panel.curves.back().speed != u) {
      if (panel.curves.size() >= PlotLimits::max_curves) bad_input("the CSV holds too many envelopes to draw");
      panel.curves.push_back(GgCurve{"", u, {}});
    }
    if (panel.curves.back().ay_ax.size() >= 1'000'000) bad_input("an envelope of more than 1000000 directions");
    // Only the car's limits: a ray cut by the model's range or the numerics leaves a gap.
    const bool limit = f[c_end] == "fold" || f[c_end] == "physical-limit";
    panel.curves.back().ay_ax.emplace_back(limit ? number_or_nan(f[c_ay]) : NAN, limit ? number_or_nan(f[c_ax]) : NAN);
    if (panel.label.empty()) panel.label = f[c_diff];
  }
  if (panel.curves.empty()) bad_input("the CSV holds no row");
  if (!label.empty()) panel.label = label;
  return panel;
}

}  // namespace cornering
