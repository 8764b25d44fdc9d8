// Handling diagrams as pictures: a curves CSV (`cornering sweep`, `cornering
// paper`) drawn by gnuplot, run as a separate process.
//
// No text from the CSV or from an option ever reaches gnuplot where it could
// be interpreted: the numbers go in as numbers, every label and title as a
// single-quoted gnuplot string (no command substitution, no macros) with its
// control characters escaped, and no file name at all: gnuplot reads its
// script from an anonymous file and writes the picture to its standard
// output, which the library checks for completeness and writes like every
// other output (OutputFile).
#pragma once

#include "cornering/error.hpp"

#include <atomic>
#include <functional>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cornering {

/// A picture that could not be drawn; kind() says whose fault it is.
class PlotError : public Error {
 public:
  enum class Kind {
    bad_input,        ///< the CSV lacks a needed column, holds no curve, or is too large to draw
    gnuplot_missing,  ///< gnuplot is not installed (Debian: apt-get install gnuplot-nox)
    gnuplot_failed,   ///< gnuplot ran and failed, or gave an incomplete picture
    io,               ///< the picture could not be written
    interrupted,      ///< the cancel flag was raised while gnuplot ran; nothing was written
  };
  PlotError(Kind kind, const std::string& message) : Error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// What to draw and how big.
struct PlotOptions {
  /// The ordinate: delta_minus_l_rho (the handling diagram, default), Mz2, xi,
  /// understeer_gradient, beta, or any numeric column of the CSV. Angles are
  /// drawn in degrees, ay in m/s^2.
  std::string y = "delta_minus_l_rho";
  /// The abscissa: ay (default), any numeric column, or for a metrics CSV
  /// (`cornering metrics`) a varied key.
  std::string x = "ay";
  /// The frame, either bound optional (`--xrange :5`); unset bounds come
  /// from the curves. A bound given wins over the automatic frame.
  std::optional<double> x_min, x_max, y_min, y_max;
  std::string title;   ///< empty: a title from the quantity, the car and the manoeuvres
  int width = 960;     ///< pixels (PNG) or points (SVG)
  int height = 640;
  /// Checked while gnuplot runs: when it becomes true gnuplot is stopped and
  /// plot_curves throws PlotError(interrupted), writing nothing.
  const std::atomic<bool>* cancel = nullptr;
};

/// The bounds on what a curves CSV may hold to be drawn: a header that would
/// go into every legend entry, or thousands of curves, make a picture no one
/// can read and cost minutes and gigabytes.
struct PlotLimits {
  static constexpr std::size_t max_header_bytes = 64 * 1024;
  static constexpr std::size_t max_columns = 1024;
  static constexpr std::size_t max_curves = 2000;
  static constexpr std::size_t max_title_chars = 60;   ///< a longer legend entry is cut, with "..."
  /// More curves than this of one study are coloured by the varied value,
  /// with a colour bar instead of a legend entry each.
  static constexpr std::size_t max_legend_curves = 8;
};

/// One curve of a curves CSV as it is drawn (the ordinate already scaled).
struct PlotSeries {
  long long id = 0;
  std::string title;  ///< legend entry (at most PlotLimits::max_title_chars)
  std::string base;   ///< the manoeuvre label: curves of different tyres share a colour
  std::string name;   ///< the curve's own part of the entry (manoeuvre, varied keys), before any file label
  std::string label;  ///< the file's label (append_curve_table), kept whole at the entry's end
  std::string vehicle, differential, tyre;  ///< the CSV's model columns (empty: not given)
  std::string wheel;  ///< --y xi with two different rear wheels: "inner" or "outer"
  std::vector<std::pair<double, double>> points;  ///< (abscissa, ordinate), both already scaled
  /// Per point: false where the steady state is unstable (`stable` = 0),
  /// drawn thin and dotted. Empty: every point stable.
  std::vector<bool> stable;
  std::size_t before_fold = 0;  ///< points up to and with the first fold (0: no fold)
  double fold_x = std::nan("");  ///< the abscissa of the first fold, also where the ordinate is empty there (K)
  bool dashed = false;          ///< drawn dashed (linear tyres, a simulated run)
  bool marked = false;          ///< each point marked (a metric against a varied key)
  /// The value of CurveTable::colour_key for this curve (NaN: none).
  double colour_value = std::nan("");
};

/// What a curves CSV holds for one ordinate.
struct CurveTable {
  std::string y_column;  ///< the CSV column drawn
  std::string y_label;   ///< the axis label
  std::string x_column = "ay";  ///< the CSV column of the abscissa
  std::string x_label = "lateral acceleration a_y [m/s^2]";  ///< enhanced text of ours
  /// Whether the labels are enhanced text of ours (M_{z2}); a column's own
  /// name (rear_axle.roll_stiffness) is drawn as it is.
  bool x_enhanced = true, y_enhanced = true;
  std::vector<PlotSeries> series;                ///< in order of first appearance
  std::vector<std::pair<double, double>> folds;  ///< fold points, drawn as dots
  std::vector<std::pair<double, double>> switches;  ///< a limited-slip clutch's stick and slip points, as circles
  std::vector<std::pair<double, double>> stability;  ///< where `stable` changes (point = stability), as triangles
  /// What colours the curves when they are more than
  /// PlotLimits::max_legend_curves (the colour bar's label; empty: no
  /// gradient, a legend entry per curve).
  std::string colour_key;
  /// The car, differential and tyres every curve shares, for the title
  /// ("compact-rwd, locked differential, magic-formula tyres"); what differs
  /// is in the legend entries instead.
  std::string model;
  bool metrics = false;  ///< read from a metrics CSV: one line per manoeuvre, a metric against a varied key
};

/// Reads a curves CSV (UTF-8, optionally with a byte-order mark, LF or CRLF
/// line ends, fields optionally double-quoted) for the ordinate `y` against
/// the abscissa `x`. A metrics CSV (`cornering metrics`: no `ay` or `point`
/// column, but `ay_limit`) gives one line per manoeuvre of the metric `y`
/// against the varied key `x`. Throws PlotError(bad_input) naming the row or
/// column at fault.
CurveTable read_curve_table(std::string_view csv_text, const std::string& y, const std::string& x = "ay");

/// Adds the curves of `from` (read from another CSV) to `into`, their legend
/// entries and colours told apart by `label` (", label" after each entry).
/// Both must draw the same ordinate. Throws PlotError(bad_input) when they do
/// not, or when the curves would be more than PlotLimits::max_curves.
void append_curve_table(CurveTable& into, CurveTable from, const std::string& label);

/// `text` as a gnuplot string expression that gnuplot takes as it is: in
/// single quotes (inside which gnuplot substitutes neither `command` nor
/// @macro), a quote drawn as the apostrophe U+2019 ('it’s': no quote character
/// ever reaches gnuplot's scanner, which otherwise expands @macros), control
/// characters written as \n, \xHH.
std::string gnuplot_quote(std::string_view text);

/// The commands that put `title` over a picture `width` pixels wide: a label
/// centred on the whole picture (gnuplot centres `set title` over the plot
/// area, so beside a legend on the right a long title ran off the picture's
/// left edge), in a smaller font when it would not fit, never enhanced text.
std::string gnuplot_title(std::string_view title, int width);

/// The gnuplot script that draws `table`: numbers we formatted, fixed
/// commands, and every text through gnuplot_quote; the picture goes to
/// gnuplot's standard output (a PNG if `png`, else an SVG).
std::string gnuplot_script(const CurveTable& table, const PlotOptions& options, bool png);

/// Draws `table` (built in code, e.g. a simulated run over a steady-state
/// curve) into `output` as plot_curves does. Throws PlotError.
void plot_table(const CurveTable& table, const std::string& output, const PlotOptions& options = {});

/// Checks before any work that `output` can take a picture: a .png or .svg
/// name in a writable folder. Throws PlotError.
void check_plot_output(const std::string& output);

/// Draws every curve of `csv_text` (one line per curve id, folds marked) into
/// `output`, a .png or .svg file, written whole or not at all. Throws PlotError.
void plot_curves(const std::string& csv_text, const std::string& output, const PlotOptions& options = {});

/// Runs gnuplot on the script `script(png)` makes (it sets the terminal,
/// pngcairo or svg, with `set output` to standard output, and holds nothing
/// but numbers of ours, fixed commands and gnuplot_quote'd text) and writes the picture into `output`
/// whole or not at all. Throws PlotError.
void render_picture(const std::function<std::string(bool png)>& script, const std::string& output,
                    const PlotOptions& options);

class Model;
struct SteadyStateMap;
/// Draws a map (map.hpp) into `output`, a .png or .svg file. Over steer (or
/// radius) and speed: the MAP, level curves of rho and of beta over the two
/// inputs with the limit and stability curves, unstable nodes shaded, nodes
/// without a steady state greyed. Over ay and speed (or radius): the handling
/// surface delta - l rho as level curves, with the constant-speed,
/// constant-steer and constant-radius curves of `model` through the grid's
/// middle node. Throws PlotError.
void plot_map(const Model& model, const SteadyStateMap& map, const std::string& output, const PlotOptions& options = {});

struct YawMomentDiagram;
/// One row of a yaw moment diagram as it is drawn.
struct YmdPanelRow {
  bool trim = false;    ///< a trim point (else a node)
  bool solved = false;  ///< the node has a balance (else it is a gap in its lines)
  double beta = NAN, delta = NAN;  ///< [rad]
  double ay = NAN;                 ///< [m/s^2]
  double Cn = NAN;                 ///< [-]
};
/// One yaw moment diagram to draw: its title, g (ay is drawn over g) and rows.
struct YmdPanel {
  std::string title;
  double gravity = 9.81;
  std::vector<YmdPanelRow> rows;
};
/// A diagram of the library (ymd.hpp) as a panel; an empty title: one from the speed and the car.
YmdPanel ymd_panel(const Model& model, const YawMomentDiagram& diagram, const std::string& title = "");
/// Whether a CSV is `cornering ymd`'s (its header has kind, beta, delta, ay and Cn).
bool is_ymd_csv(std::string_view csv_text);
/// A `cornering ymd` CSV as a panel (ay over the standard g = 9.81 m/s^2);
/// an empty title: one from its speed and car. Throws PlotError.
YmdPanel read_ymd_panel(std::string_view csv_text, const std::string& title = "");
/// Draws yaw moment diagrams side by side (at most 6, three to a row) in one
/// frame: Cn over ay / g, the lines of constant steer (blue) and of constant
/// sideslip (red, dashed) with their values in degrees, the trim points on
/// the axis and the limit (the node of largest |ay|) marked. Throws PlotError.
void plot_ymd_panels(const std::vector<YmdPanel>& panels, const std::string& output, const PlotOptions& options = {});
/// The same for one diagram of `model`.
void plot_ymd(const Model& model, const YawMomentDiagram& diagram, const std::string& output,
              const PlotOptions& options = {});

struct GgEnvelope;
/// One g-g envelope to draw: its name in the legend and its points in the
/// order of their direction (NaN where a ray found nothing).
struct GgCurve {
  std::string label;
  double speed = 0.0;
  std::vector<std::pair<double, double>> ay_ax;  ///< [m/s^2]
};
/// Envelopes to draw in one frame (a file, a car, a differential).
struct GgPanel {
  std::string label;
  std::vector<GgCurve> curves;
};
/// The envelopes of `model` as a panel (an empty label: the differential).
GgPanel gg_panel(const Model& model, const std::vector<GgEnvelope>& envelopes, const std::string& label = "");
/// Whether a CSV is `cornering gg`'s (its header has speed, theta, ay, ax, r and end).
bool is_gg_csv(std::string_view csv_text);
/// A `cornering gg` CSV as a panel; an empty label: its differential. Throws PlotError.
GgPanel read_gg_panel(std::string_view csv_text, const std::string& label = "");
/// Draws every envelope of every panel in one frame of the (ay, ax) plane,
/// equal scales, one colour per envelope: several cars or differentials
/// overlaid, or a g-g-V diagram (one envelope per speed). Throws PlotError.
void plot_gg_panels(const std::vector<GgPanel>& panels, const std::string& output, const PlotOptions& options = {});

}  // namespace cornering
