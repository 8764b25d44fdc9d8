// Pictures of g-g envelopes (plot.hpp, plot_gg_panels): each envelope a
// closed line in the (ay, ax) plane with equal scales, several overlaid.
#include "cornering/gg/gg.hpp"
#include "cornering/io/csv.hpp"
#include "cornering/plot/plot.hpp"
#include "cornering/vehicle/model.hpp"
#include "plot_detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace cornering {

namespace {

using detail::number;

std::string speed_label(double u) { return "u = " + number(std::round(u * 100) / 100) + " m/s"; }

}  // namespace

GgPanel gg_panel(const Model& model, const std::vector<GgEnvelope>& envelopes, const std::string& label) {
  GgPanel p;
  const ModelLabels labels = model_labels(model);
  p.label = label.empty() ? labels.differential : label;
  for (const GgEnvelope& e : envelopes) {
    if (e.points.empty()) continue;
    GgCurve c;
    c.speed = e.speed;
    // Only the car's limits: a ray cut by the model's range or the numerics leaves a gap.
    for (const GgPoint& q : e.points) c.ay_ax.emplace_back(q.limit() ? q.ay : NAN, q.limit() ? q.ax : NAN);
    p.curves.push_back(std::move(c));
  }
  return p;
}

void plot_gg_panels(const std::vector<GgPanel>& panels, const std::string& output, const PlotOptions& options) {
  check_plot_output(output);
  std::size_t curves = 0;
  for (const GgPanel& p : panels) curves += p.curves.size();
  if (curves == 0) throw PlotError(PlotError::Kind::bad_input, "no g-g envelope to draw");
  if (curves > PlotLimits::max_curves) {
    throw PlotError(PlotError::Kind::bad_input, "more than " + std::to_string(PlotLimits::max_curves) + " envelopes");
  }
  static const char* const palette[] = {"#1b7837", "#762a83", "#e08214", "#2166ac", "#b2182b",
                                        "#4d4d4d", "#35978f", "#c51b7d", "#8c510a", "#5aae61"};
  auto script = [&](bool png) {
    std::ostringstream gp, plots;
    gp.precision(10);
    gp << detail::gnuplot_terminal(options, png);
    gp << "set grid lc rgb '#e0e0e0'\nset key outside right top box font ',9'\nset size ratio -1\n";
    gp << "set xlabel " << gnuplot_quote("lateral acceleration a_y [m/s^2]") << "\nset ylabel "
       << gnuplot_quote("longitudinal acceleration a_x [m/s^2] (> 0 traction, < 0 braking)") << "\n";
    gp << "set xzeroaxis lt -1 lw 1\nset yzeroaxis lt -1 lw 1\n";
    if (options.x_min || options.x_max) {
      gp << "set xrange [" << (options.x_min ? number(*options.x_min) : "*") << ":"
         << (options.x_max ? number(*options.x_max) : "*") << "]\n";
    }
    if (options.y_min || options.y_max) {
      gp << "set yrange [" << (options.y_min ? number(*options.y_min) : "*") << ":"
         << (options.y_max ? number(*options.y_max) : "*") << "]\n";
    }
    const std::string title = options.title.empty() ? "g-g envelope" : options.title;
    gp << gnuplot_title(detail::bounded_title(title), options.width);
    std::size_t k = 0;
    for (const GgPanel& p : panels) {
      for (const GgCurve& c : p.curves) {
        std::ostringstream data;
        data.precision(10);
        bool open = false;
        const std::pair<double, double>* first = nullptr;
        for (const auto& [ay, ax] : c.ay_ax) {
          if (!std::isfinite(ay) || !std::isfinite(ax)) {
            if (open) data << "\n";
            open = false;
            continue;
          }
          data << ay << ' ' << ax << '\n';
          open = true;
        }
        // Closed when the first direction found its limit too.
        if (!c.ay_ax.empty() && std::isfinite(c.ay_ax.front().first) && open) first = &c.ay_ax.front();
        if (first) data << first->first << ' ' << first->second << '\n';
        gp << "$g" << k << " << EOD\n" << data.str() << "EOD\n";
        std::string name = panels.size() > 1 || p.curves.size() == 1 ? p.label : "";
        if (p.curves.size() > 1 || panels.size() == 1) name += (name.empty() ? "" : ", ") + speed_label(c.speed);
        // One envelope per speed of one car (a g-g-V diagram): blue (slow) to red (fast).
        std::string colour = palette[k % (sizeof palette / sizeof *palette)];
        if (panels.size() == 1 && p.curves.size() > 1) {
          const double f = double(&c - p.curves.data()) / double(p.curves.size() - 1);
          char buf[16];
          std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(33 + f * (178 - 33))),
                        static_cast<int>(std::lround(102 + f * (24 - 102))), static_cast<int>(std::lround(172 + f * (43 - 172))));
          colour = buf;
        }
        plots << (plots.tellp() > 0 ? ", " : "") << "$g" << k << " using 1:2 with linespoints lw 2 pt 7 ps 0.4 lc rgb '"
              << colour << "' title " << gnuplot_quote(detail::bounded_title(name));
        ++k;
      }
    }
    gp << "plot " << plots.str() << "\n";
    return gp.str();
  };
  render_picture(script, output, options);
}

}  // namespace cornering
