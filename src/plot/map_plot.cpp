// Pictures of maps (plot.hpp, plot_map): level curves by marching squares
// on the grid of nodes, the boundary curves as traced, gnuplot to draw.
#include "cornering/continuation/continuation.hpp"
#include "cornering/io/csv.hpp"
#include "cornering/map/map.hpp"
#include "cornering/plot/plot.hpp"
#include "plot_detail.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

namespace cornering {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

/// A field over the grid: f[j * nx + i], NaN where a node has no steady state.
struct Field {
  std::size_t nx = 0, ny = 0;
  std::vector<double> x, y, f;
  double at(std::size_t i, std::size_t j) const { return f[j * nx + i]; }
};

/// Segments of the level curve f = c, by marching squares over the cells
/// whose four corners are defined; each segment two lines of "x y", then a
/// blank line (gnuplot draws them unconnected).
void level_segments(const Field& F, double c, std::ostringstream& out, double& label_x, double& label_y) {
  label_x = label_y = NAN;
  std::size_t count = 0;
  auto cross = [&](double x0, double y0, double f0, double x1, double y1, double f1, double& xe, double& ye) {
    const double w = (c - f0) / (f1 - f0);
    xe = x0 + w * (x1 - x0);
    ye = y0 + w * (y1 - y0);
  };
  for (std::size_t j = 0; j + 1 < F.ny; ++j) {
    for (std::size_t i = 0; i + 1 < F.nx; ++i) {
      const double f[4] = {F.at(i, j), F.at(i + 1, j), F.at(i + 1, j + 1), F.at(i, j + 1)};
      const double xs[4] = {F.x[i], F.x[i + 1], F.x[i + 1], F.x[i]};
      const double ys[4] = {F.y[j], F.y[j], F.y[j + 1], F.y[j + 1]};
      if (!std::all_of(f, f + 4, [](double v) { return std::isfinite(v); })) continue;
      double px[4], py[4];
      int n = 0;
      for (int e = 0; e < 4; ++e) {
        const int a = e, b = (e + 1) % 4;
        if ((f[a] < c) != (f[b] < c)) {
          cross(xs[a], ys[a], f[a], xs[b], ys[b], f[b], px[n], py[n]);
          ++n;
        }
      }
      for (int k = 0; k + 1 < n; k += 2) {
        out << px[k] << ' ' << py[k] << '\n' << px[k + 1] << ' ' << py[k + 1] << "\n\n";
        if (++count == 1 || (count % 7 == 0 && !std::isfinite(label_x))) {
          label_x = 0.5 * (px[k] + px[k + 1]);
          label_y = 0.5 * (py[k] + py[k + 1]);
        }
      }
    }
  }
}

/// About `n` round levels spanning [lo, hi] (none when the span is only
/// rounding: a field of one value has no level curves).
std::vector<double> nice_levels(double lo, double hi, int n) {
  std::vector<double> levels;
  if (!(std::isfinite(lo) && std::isfinite(hi)) || !(hi - lo > 1e-9 * std::max(std::abs(lo), std::abs(hi)))) return levels;
  const double raw = (hi - lo) / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * p;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  }
  // Whole multiples of the step, at most 4 n of them.
  const double first = std::ceil(lo / step), last = std::floor(hi / step);
  for (double k = first; k <= last && levels.size() < static_cast<std::size_t>(4 * n); k += 1.0) {
    const double v = k * step;
    if (v > lo && v < hi) levels.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  }
  return levels;
}

using detail::number;

/// The field of one quantity of the nodes (scaled).
Field field_of(const SteadyStateMap& map, const std::function<double(const MapPoint&)>& value, double x_scale) {
  Field F;
  F.nx = map.grid.first.size();
  F.ny = map.grid.second.size();
  for (double x : map.grid.first) F.x.push_back(x * x_scale);
  F.y = map.grid.second;
  F.f.assign(F.nx * F.ny, NAN);
  for (const MapPoint& p : map.nodes) {
    if (p.status != MapStatus::solved || p.i < 0 || p.j < 0) continue;
    const std::size_t i = static_cast<std::size_t>(p.i), j = static_cast<std::size_t>(p.j);
    if (i < F.nx && j < F.ny) F.f[j * F.nx + i] = value(p);
  }
  return F;
}

/// The level curves of a field as datablock `name`, their labels as gnuplot labels.
void draw_levels(std::ostringstream& gp, std::ostringstream& plots, const Field& F, const std::string& name,
                 int count, const std::string& colour, const std::string& dash, const std::string& title,
                 const std::string& unit, int& tag) {
  const std::string style = "lw 1.2 " + dash + " lc rgb '" + colour + "'";
  double lo = INFINITY, hi = -INFINITY;
  for (double v : F.f) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  std::ostringstream data;
  data.precision(10);
  bool any = false;
  for (double c : nice_levels(lo, hi, count)) {
    double lx, ly;
    const std::size_t before = data.str().size();
    level_segments(F, c, data, lx, ly);
    if (data.str().size() == before) continue;
    any = true;
    if (std::isfinite(lx) && std::isfinite(ly)) {
      gp << "set label " << ++tag << " " << gnuplot_quote(number(c)) << " at " << lx << "," << ly
         << " front font ',8' tc rgb '" << colour << "'\n";
    }
  }
  if (!any) return;
  gp << "$" << name << " << EOD\n" << data.str() << "EOD\n";
  plots << (plots.tellp() > 0 ? ", " : "") << "$" << name << " using 1:2 with lines " << style << " title "
        << gnuplot_quote(title + " [" + unit + "]");
}

/// The unstable nodes and those without a steady state, as boxes a grid cell wide.
void draw_cells(std::ostringstream& gp, std::ostringstream& plots, const SteadyStateMap& map, double x_scale) {
  const auto& gx = map.grid.first;
  const auto& gy = map.grid.second;
  auto half = [](const std::vector<double>& v, std::size_t k) {
    if (v.size() < 2) return 0.5;
    const double left = k > 0 ? v[k] - v[k - 1] : v[k + 1] - v[k];
    const double right = k + 1 < v.size() ? v[k + 1] - v[k] : v[k] - v[k - 1];
    return 0.25 * (std::abs(left) + std::abs(right));
  };
  std::ostringstream unstable, none;
  for (const MapPoint& p : map.nodes) {
    if (p.i < 0 || p.j < 0) continue;
    const std::size_t i = static_cast<std::size_t>(p.i), j = static_cast<std::size_t>(p.j);
    if (i >= gx.size() || j >= gy.size()) continue;
    const double x = gx[i] * x_scale, y = gy[j], dx = half(gx, i) * std::abs(x_scale), dy = half(gy, j);
    std::ostringstream& to = p.status != MapStatus::solved ? none : unstable;
    if (p.status == MapStatus::solved && (p.state.stable || !p.state.stability_judged)) continue;  // (quasi-steady: not judged)
    to << x << ' ' << y << ' ' << dx << ' ' << dy << '\n';
  }
  if (!none.str().empty()) {
    gp << "$none << EOD\n" << none.str() << "EOD\n";
    plots << (plots.tellp() > 0 ? ", " : "") << "$none using 1:2:3:4 with boxxyerror fs solid 0.35 noborder "
          << "lc rgb '#b0b0b0' title 'no steady state on the principal branch'";
  }
  if (!unstable.str().empty()) {
    gp << "$unstable << EOD\n" << unstable.str() << "EOD\n";
    plots << (plots.tellp() > 0 ? ", " : "") << "$unstable using 1:2:3:4 with boxxyerror fs solid 0.35 noborder "
          << "lc rgb '#f4a582' title 'unstable (steer and drive torque held)'";
  }
}

/// A boundary curve, branch by branch, as datablock `name`.
void draw_curve(std::ostringstream& gp, std::ostringstream& plots, const std::vector<MapPoint>& points,
                const std::string& name, const std::string& style, const std::string& title, double x_scale) {
  if (points.empty()) return;
  std::ostringstream data;
  data.precision(10);
  int branch = points.front().branch;
  for (const MapPoint& p : points) {
    if (p.branch != branch) data << "\n";
    branch = p.branch;
    if (std::isfinite(p.first) && std::isfinite(p.second)) data << p.first * x_scale << ' ' << p.second << '\n';
  }
  gp << "$" << name << " << EOD\n" << data.str() << "EOD\n";
  plots << (plots.tellp() > 0 ? ", " : "") << "$" << name << " using 1:2 with lines " << style << " title "
        << gnuplot_quote(title);
}

/// The three manoeuvres through the middle node of an ay plane, as (ay, u)
/// or (ay, R) points up to their first fold.
void draw_manoeuvres(std::ostringstream& gp, std::ostringstream& plots, const Model& model, const SteadyStateMap& map) {
  const MapPoint* mid = nullptr;
  double best = INFINITY;
  const double cx = 0.5 * (map.grid.first.front() + map.grid.first.back());
  const double cy = 0.5 * (map.grid.second.front() + map.grid.second.back());
  const double sx = std::max(1e-9, std::abs(map.grid.first.back() - map.grid.first.front()));
  const double sy = std::max(1e-9, std::abs(map.grid.second.back() - map.grid.second.front()));
  for (const MapPoint& p : map.nodes) {
    // (A state at ay = 0 has no radius and a steer angle of 0: no manoeuvre through it.)
    if (p.status != MapStatus::solved || !(std::abs(p.state.ay) > 0.0) || !std::isfinite(1.0 / p.state.rho)) continue;
    const double d = std::hypot((p.first - cx) / sx, (p.second - cy) / sy);
    if (d < best) {
      best = d;
      mid = &p;
    }
  }
  if (!mid) return;
  const SteadyState& s = mid->state;
  const bool radius_plane = map.grid.plane == MapPlane::ay_radius;
  const struct {
    Manoeuvre m;
    const char* name;
    const char* style;
  } curves[] = {
      {Manoeuvre::constant_speed(s.u), "constant speed u = ", "lw 2.5 lc rgb '#1b7837'"},
      {Manoeuvre::constant_steer(s.delta), "constant steer delta = ", "lw 2.5 lc rgb '#762a83'"},
      {Manoeuvre::constant_radius(1.0 / s.rho), "constant radius R = ", "lw 2.5 lc rgb '#e08214'"},
  };
  CurveTracer tracer(model);
  int k = 0;
  for (const auto& c : curves) {
    const Curve curve = tracer.trace(c.m);
    std::ostringstream data;
    data.precision(10);
    for (const CurvePoint& p : curve.points) {
      const double y = radius_plane ? 1.0 / p.state.rho : p.state.u;
      if (std::isfinite(y)) data << p.state.ay << ' ' << y << '\n';
      if (p.kind == PointKind::fold) break;
    }
    const std::string held = c.m.kind == ManoeuvreKind::constant_steer
                                 ? number(std::round(c.m.held * kDeg * 1000) / 1000) + " deg"
                                 : number(std::round(c.m.held * 100) / 100) +
                                       (c.m.kind == ManoeuvreKind::constant_speed ? " m/s" : " m");
    gp << "$man" << k << " << EOD\n" << data.str() << "EOD\n";
    plots << ", $man" << k << " using 1:2 with lines " << c.style << " title " << gnuplot_quote(c.name + held);
    ++k;
  }
  gp << "set object 1 circle at " << mid->first << "," << mid->second << " size char 0.6 front fs solid fc rgb 'black'\n";
}

}  // namespace

void plot_map(const Model& model, const SteadyStateMap& map, const std::string& output, const PlotOptions& options) {
  check_plot_output(output);
  if (map.grid.first.size() < 2 || map.grid.second.size() < 2) {
    throw PlotError(PlotError::Kind::bad_input, "a map picture needs at least 2 x 2 nodes");
  }
  if (map.grid.first.front() == map.grid.first.back() || map.grid.second.front() == map.grid.second.back()) {
    throw PlotError(PlotError::Kind::bad_input, "a map picture needs inputs that span a range (first and last differ)");
  }
  if (std::none_of(map.nodes.begin(), map.nodes.end(), [](const MapPoint& p) { return p.status == MapStatus::solved; })) {
    throw PlotError(PlotError::Kind::bad_input, "no node of the map has a steady state: nothing to draw");
  }
  const MapPlane plane = map.grid.plane;
  const bool surface = plane == MapPlane::ay_speed || plane == MapPlane::ay_radius;
  const double x_scale = plane == MapPlane::steer_speed ? kDeg : 1.0;
  const ModelLabels labels = model_labels(model);
  auto script = [&](bool png) {
    std::ostringstream gp, plots;
    gp.precision(10);
    gp << detail::gnuplot_terminal(options, png);
    gp << "set grid lc rgb '#e0e0e0'\nset key outside below center horizontal maxrows 3 box font ',9'\nset bmargin 12\n";
    const char* x_label = plane == MapPlane::steer_speed    ? "steer angle δ [deg]"
                          : plane == MapPlane::radius_speed ? "turning radius R [m]"
                                                            : "lateral acceleration a_y [m/s^2]";
    const char* y_label = plane == MapPlane::ay_radius ? "turning radius R [m]" : "forward speed u [m/s]";
    gp << "set xlabel " << gnuplot_quote(x_label) << "\nset ylabel " << gnuplot_quote(y_label) << "\n";
    const std::string car = labels.vehicle + ", " + labels.differential + " differential, " + labels.tyre + " tyres";
    const std::string title = options.title.empty()
                                  ? (surface ? "Handling surface δ − lρ [deg]: " : "MAP: ") + car
                                  : options.title;
    gp << gnuplot_title(title, options.width);
    gp << "set xrange [" << map.grid.first.front() * x_scale << ":" << map.grid.first.back() * x_scale << "]\n";
    gp << "set yrange [" << map.grid.second.front() << ":" << map.grid.second.back() << "]\n";
    if (map.grid.first.front() > map.grid.first.back()) gp << "set xrange reverse\n";
    int tag = 0;
    if (!surface) {
      draw_cells(gp, plots, map, x_scale);
      draw_levels(gp, plots, field_of(map, [](const MapPoint& p) { return p.state.rho; }, x_scale), "rho", 10,
                  "#2166ac", "", "level curves of ρ", "1/m", tag);
      draw_levels(gp, plots, field_of(map, [](const MapPoint& p) { return p.state.beta * kDeg; }, x_scale), "beta", 8,
                  "#b2182b", "dt 2", "level curves of β", "deg", tag);
    } else {
      draw_levels(gp, plots, field_of(map, [](const MapPoint& p) { return p.state.delta_minus_l_rho * kDeg; }, 1.0),
                  "H", 12, "#2166ac", "", "level curves of δ − lρ", "deg", tag);
    }
    draw_curve(gp, plots, map.boundaries.fold, "fold", "lw 3 lc rgb 'black'", surface ? "limit: the handling curves fold (largest a_y)"
                       : "limit: the handling curves fold (largest a_y)",
               x_scale);
    draw_curve(gp, plots, map.boundaries.edge, "edge", "lw 3 lc rgb '#4d4d4d'",
               "edge: the largest steer angle at each speed (the map folds back)", x_scale);
    draw_curve(gp, plots, map.boundaries.stability, "stab", "lw 2.5 dt 4 lc rgb '#c51b7d'",
               "stability lost (max Re λ = 0) on the principal branch", x_scale);
    if (surface) draw_manoeuvres(gp, plots, model, map);
    gp << "plot " << plots.str() << "\n";
    return gp.str();
  };
  render_picture(script, output, options);
}

}  // namespace cornering
