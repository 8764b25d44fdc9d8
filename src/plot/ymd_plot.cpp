// Pictures of yaw moment diagrams (plot.hpp, plot_ymd and plot_ymd_panels):
// Cn over ay / g, the lines of constant steer and of constant sideslip in
// two colour families with their values, the trim points on the axis and
// the limit marked; several diagrams side by side. gnuplot draws them with
// the same pieces as every picture (numbers of ours, quoted text only).
#include "cornering/io/csv.hpp"
#include "cornering/plot/plot.hpp"
#include "cornering/vehicle/model.hpp"
#include "cornering/ymd/ymd.hpp"
#include "plot_detail.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace cornering {

namespace {

using detail::number;

/// An angle for a label: at most 3 decimals, no trailing zeros.
std::string degrees(double rad) {
  const double d = std::round(rad * detail::kDegPerRad * 1000.0) / 1000.0;
  return number(d == 0.0 ? 0.0 : d);
}

/// At most `n` of the sorted distinct values, spread evenly, 0 among them if present.
std::vector<double> some_of(std::vector<double> values, std::size_t n) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  if (values.size() <= n) return values;
  std::vector<double> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(values[(k * (values.size() - 1) + (n - 1) / 2) / (n - 1)]);
  const auto zero = std::find(values.begin(), values.end(), 0.0);
  if (zero != values.end() && std::find(out.begin(), out.end(), 0.0) == out.end()) {
    // replace the nearest chosen value by 0
    auto nearest = std::min_element(out.begin(), out.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
    *nearest = 0.0;
    std::sort(out.begin(), out.end());
  }
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// A colour of a family (blue for steer, red for sideslip) for position f in [0, 1].
std::string family_colour(bool steer, double f) {
  // From light to dark along the family.
  const double a = 0.35 + 0.65 * f;
  int r, g, b;
  if (steer) {
    r = static_cast<int>(std::lround(198 - a * (198 - 8)));
    g = static_cast<int>(std::lround(219 - a * (219 - 48)));
    b = static_cast<int>(std::lround(239 - a * (239 - 107)));
  } else {
    r = static_cast<int>(std::lround(253 - a * (253 - 165)));
    g = static_cast<int>(std::lround(174 - a * (174 - 0)));
    b = static_cast<int>(std::lround(97 - a * (97 - 38)));
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", r, g, b);
  return buf;
}

/// One panel: its lines, trim points and limit, into the script.
void draw_panel(std::ostringstream& gp, const YmdPanel& panel, int index, int tag_base) {
  const double g = panel.gravity;
  std::vector<double> betas, deltas;
  for (const YmdPanelRow& r : panel.rows) {
    if (r.trim) continue;
    betas.push_back(r.beta);
    deltas.push_back(r.delta);
  }
  const std::vector<double> steer_lines = some_of(deltas, 11);
  const std::vector<double> slip_lines = some_of(betas, 11);
  std::ostringstream plots;
  int tag = tag_base;
  auto line = [&](bool steer, double value, std::size_t k, std::size_t count) {
    std::vector<const YmdPanelRow*> pts;
    for (const YmdPanelRow& r : panel.rows) {
      if (!r.trim && (steer ? r.delta : r.beta) == value) pts.push_back(&r);
    }
    std::sort(pts.begin(), pts.end(),
              [&](const YmdPanelRow* a, const YmdPanelRow* b) { return steer ? a->beta < b->beta : a->delta < b->delta; });
    std::ostringstream data;
    data.precision(10);
    const YmdPanelRow* last = nullptr;
    bool open = false;
    for (const YmdPanelRow* p : pts) {
      if (!p->solved) {
        if (open) data << "\n";
        open = false;
        continue;
      }
      data << p->ay / g << ' ' << p->Cn << '\n';
      open = true;
      last = p;
    }
    if (!last) return;
    const std::string name = std::string(steer ? "s" : "b") + std::to_string(index) + "_" + std::to_string(k);
    gp << "$" << name << " << EOD\n" << data.str() << "EOD\n";
    const double f = count > 1 ? double(k) / double(count - 1) : 1.0;
    const std::string title =
        k == 0 ? "title " + gnuplot_quote(steer ? "constant steer δ [deg]" : "constant sideslip β [deg]") : "notitle";
    plots << (plots.tellp() > 0 ? ", " : "") << "$" << name << " using 1:2 with lines lw " << (steer ? "2" : "1.5")
          << (steer ? "" : " dt 2") << " lc rgb '" << family_colour(steer, f) << "' " << title;
    // The value: a steer line's at its node nearest beta = 0 (spread along
    // the Cn axis), a sideslip line's at its largest steer angle.
    const YmdPanelRow* at = last;
    if (steer) {
      for (const YmdPanelRow* p : pts) {
        if (p->solved && std::abs(p->beta) < std::abs(at->beta)) at = p;
      }
    }
    gp << "set label " << ++tag << " " << gnuplot_quote((steer ? "δ " : "β ") + degrees(value)) << " at "
       << number(at->ay / g) << "," << number(at->Cn) << " offset 0.5," << (steer ? "0.4" : "-0.7")
       << " font ',8' tc rgb '" << family_colour(steer, 1.0) << "' front\n";
  };
  for (std::size_t k = 0; k < steer_lines.size(); ++k) line(true, steer_lines[k], k, steer_lines.size());
  for (std::size_t k = 0; k < slip_lines.size(); ++k) line(false, slip_lines[k], k, slip_lines.size());
  // The trim points, and the limit.
  std::ostringstream trim;
  trim.precision(10);
  const YmdPanelRow* limit = nullptr;
  bool any_trim = false;
  for (const YmdPanelRow& r : panel.rows) {
    if (!r.solved) continue;
    if (r.trim) {
      trim << r.ay / g << ' ' << r.Cn << '\n';
      any_trim = true;
    } else if (!limit || std::abs(r.ay) > std::abs(limit->ay) || (std::abs(r.ay) == std::abs(limit->ay) && r.ay > 0.0)) {
      limit = &r;
    }
  }
  if (any_trim) {
    gp << "$trim" << index << " << EOD\n" << trim.str() << "EOD\n";
    plots << ", $trim" << index << " using 1:2 with points pt 7 ps 0.9 lc rgb 'black' title 'trim (N = 0)'";
  }
  if (limit) {
    gp << "$limit" << index << " << EOD\n" << number(limit->ay / g) << ' ' << number(limit->Cn) << "\nEOD\n";
    plots << ", $limit" << index << " using 1:2 with points pt 6 ps 2.2 lw 2 lc rgb '#e08214' title "
          << gnuplot_quote("limit: a_y/g = " + number(std::round(limit->ay / g * 1000) / 1000) +
                                   ", C_N = " + number(std::round(limit->Cn * 10000) / 10000));
  }
  gp << "set title " << gnuplot_quote(detail::bounded_to(panel.title, 160)) << " noenhanced font ',10'\n";
  gp << "plot " << plots.str() << "\n";
  for (int t = tag_base + 1; t <= tag; ++t) gp << "unset label " << t << "\n";
}

}  // namespace

void plot_ymd_panels(const std::vector<YmdPanel>& panels, const std::string& output, const PlotOptions& options) {
  check_plot_output(output);
  if (panels.empty()) throw PlotError(PlotError::Kind::bad_input, "no yaw moment diagram to draw");
  if (panels.size() > 6) throw PlotError(PlotError::Kind::bad_input, "at most 6 yaw moment diagrams side by side");
  for (const YmdPanel& p : panels) {
    if (std::none_of(p.rows.begin(), p.rows.end(), [](const YmdPanelRow& r) { return r.solved && !r.trim; })) {
      throw PlotError(PlotError::Kind::bad_input,
                      "no node of the diagram " + detail::bounded_title(p.title) + " has a balance: nothing to draw");
    }
    if (!(p.gravity > 0.0)) throw PlotError(PlotError::Kind::bad_input, "a diagram needs g > 0");
  }
  // One frame for every panel, so that they compare at a glance.
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const YmdPanel& p : panels) {
    for (const YmdPanelRow& r : p.rows) {
      if (!r.solved) continue;
      x0 = std::min(x0, r.ay / p.gravity);
      x1 = std::max(x1, r.ay / p.gravity);
      y0 = std::min(y0, r.Cn);
      y1 = std::max(y1, r.Cn);
    }
  }
  const double px = 0.06 * std::max(1e-3, x1 - x0), py = 0.06 * std::max(1e-4, y1 - y0);
  auto script = [&](bool png) {
    std::ostringstream gp;
    gp.precision(10);
    PlotOptions o = options;
    o.width = options.width * static_cast<int>(panels.size() > 1 ? std::min<std::size_t>(panels.size(), 3) : 1);
    if (panels.size() > 1 && options.width == PlotOptions{}.width) o.width = 640 * std::min<std::size_t>(panels.size(), 3);
    gp << detail::gnuplot_terminal(o, png);
    gp << "set grid lc rgb '#e0e0e0'\nset key outside below center horizontal box font ',9'\n";
    gp << "set xlabel " << gnuplot_quote("lateral acceleration a_y / g [-]") << "\nset ylabel "
       << gnuplot_quote("yaw moment coefficient C_N = N / (m g l) [-]") << "\n";
    gp << "set xzeroaxis lt -1 lw 1\nset yzeroaxis lt -1 lw 1\n";
    gp << "set xrange [" << number(options.x_min.value_or(x0 - px)) << ":" << number(options.x_max.value_or(x1 + px))
       << "]\n";
    gp << "set yrange [" << number(options.y_min.value_or(y0 - py)) << ":" << number(options.y_max.value_or(y1 + py))
       << "]\n";
    const std::size_t rows = (panels.size() + 2) / 3, cols = std::min<std::size_t>(panels.size(), 3);
    if (panels.size() > 1) {
      gp << "set multiplot layout " << rows << "," << cols;
      if (!options.title.empty()) gp << " title " << gnuplot_quote(detail::bounded_title(options.title));
      gp << "\n";
    }
    for (std::size_t k = 0; k < panels.size(); ++k) {
      YmdPanel p = panels[k];
      if (panels.size() == 1 && !options.title.empty()) p.title = options.title;
      draw_panel(gp, p, static_cast<int>(k), static_cast<int>(k) * 1000);
    }
    if (panels.size() > 1) gp << "unset multiplot\n";
    return gp.str();
  };
  render_picture(script, output, options);
}

YmdPanel ymd_panel(const Model& model, const YawMomentDiagram& d, const std::string& title) {
  YmdPanel p;
  p.gravity = model.vehicle().gravity;
  const ModelLabels labels = model_labels(model);
  p.title = !title.empty() ? title
                           : "Yaw moment diagram at u = " + number(d.grid.speed) + " m/s: " + labels.vehicle + ", " +
                                 labels.differential + " differential, " + labels.tyre + " tyres";
  auto add = [&](const YmdPoint& q) {
    YmdPanelRow r;
    r.trim = q.kind == YmdPointKind::trim;
    r.beta = q.beta;
    r.delta = q.delta;
    r.solved = q.status == YmdStatus::solved;
    r.ay = r.solved ? q.state.ay : NAN;
    r.Cn = q.Cn;
    p.rows.push_back(r);
  };
  for (const YmdPoint& q : d.nodes) {
    if (q.status != YmdStatus::interrupted) add(q);
  }
  for (const YmdPoint& q : d.trim) add(q);
  return p;
}

void plot_ymd(const Model& model, const YawMomentDiagram& d, const std::string& output, const PlotOptions& options) {
  plot_ymd_panels({ymd_panel(model, d, "")}, output, options);
}

}  // namespace cornering
