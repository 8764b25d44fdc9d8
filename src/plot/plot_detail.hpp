// What the files of the plots share (not installed). The pictures are made in
// four steps, one file each:
//
//   read_csv.cpp     a curves or metrics CSV -> CurveTable (read_curve_table)
//   curve_table.cpp  table operations: naming the curves, their colours, appending a file (append_curve_table)
//   script.cpp       CurveTable -> the gnuplot script (quoting, titles, legends, styles, frame)
//   gnuplot.cpp      running gnuplot safely on a script: memory files, no shell, signals, complete pictures
//
// axes.cpp says how a column is drawn (its label and scale, from the result
// tables of columns.hpp); map_plot.cpp draws a map with the same pieces.
#pragma once

#include "cornering/plot/plot.hpp"
#include "cornering/steady_state/manoeuvre.hpp"

#include <string>
#include <utility>
#include <vector>

namespace cornering::detail {

constexpr double kDegPerRad = degrees_from_radians(1.0);
/// The understeer gradient is drawn in deg/g; a curves CSV does not hold the
/// car's g, so the standard 9.81 m/s^2 is used (and said on the axis).
constexpr double kStandardG = 9.81;

/// How a column is drawn.
struct Axis {
  std::string column;
  std::string label;
  double scale = 1.0;
  std::string second = {};  ///< drawn with `column` where the two differ (xi: both rear wheels)
  bool enhanced = true;     ///< the label is enhanced text of ours (M_{z2}); else drawn as it is
};

/// How the column `name` (or `xi`, both rear wheels' spins) is drawn: its CSV
/// column, axis label and scale, from the column's unit and label in the
/// result tables (find_column).
Axis axis_of(const std::string& name);
/// An empty table drawing y against x.
CurveTable table_with_axes(const Axis& x, const Axis& y);
/// A curve's name from its manoeuvre and held value ("u = 20 m/s", "δ = 2 deg").
std::string held_label(const std::string& manoeuvre, double held);
/// The colour bar's label for the held value of `manoeuvre`, and its scale.
std::pair<std::string, double> held_axis(const std::string& manoeuvre);

/// At most `limit` (> 3) bytes, cut at a UTF-8 character boundary and marked "...".
std::string bounded_to(std::string s, std::size_t limit);
/// At most PlotLimits::max_title_chars bytes, cut at a UTF-8 character boundary.
std::string bounded_title(std::string s);
/// What colours the curves of one study when they are too many for a legend
/// (CurveTable::colour_key): per curve the varied keys' values, manoeuvre and
/// held value.
void choose_colour_key(CurveTable& table, const std::vector<std::string>& keys,
                       const std::vector<std::vector<double>>& values, const std::vector<std::string>& manoeuvres,
                       const std::vector<double>& held);
/// Legend entries, colours and the title's model part of every curve.
void name_curves(CurveTable& table);

/// The commands that open a picture: UTF-8, the terminal (pngcairo or svg)
/// of `options`' size, the output to gnuplot's standard output.
std::string gnuplot_terminal(const PlotOptions& options, bool png);

/// A number of ours for a gnuplot script or a label: 12 significant digits.
std::string number(double x);

/// The extension of `path` in lower case (".svg"), empty if none.
std::string lower_extension(const std::string& path);

}  // namespace cornering::detail
