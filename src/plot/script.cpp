// The gnuplot script of a CurveTable (plot.hpp, gnuplot_script): quoting,
// titles, legend entries, line styles and the frame. The script holds
// numbers we formatted and strings through gnuplot_quote, nothing else: no
// file name, no text from the CSV or the options outside single quotes.
#include "plot_detail.hpp"

#include "cornering/io/text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

namespace cornering {

using namespace detail;

namespace {

/// An axis label without its enhanced-text markup, for a title (which is not
/// enhanced): M_{z2} -> Mz2, a_y -> ay, m/s^2 -> m/s².
std::string plain_text(const std::string& label) {
  std::string out;
  for (std::size_t i = 0; i < label.size(); ++i) {
    const char c = label[i];
    const char next = i + 1 < label.size() ? label[i + 1] : '\0';
    if ((c == '_' || c == '^') && next == '{') continue;
    if (c == '{' || c == '}') continue;
    if (c == '^' && next == '2') {
      out += "\xC2\xB2";  // ²
      ++i;
      continue;
    }
    if (c == '_' && std::isalnum(static_cast<unsigned char>(next))) continue;
    out += c;
  }
  return out;
}

}  // namespace

std::string gnuplot_title(std::string_view title, int width) {
  std::size_t chars = 0;  // characters, not bytes: a UTF-8 continuation byte starts none
  for (const char c : title) chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  // pngcairo and svg draw 'sans,11' at about 0.68 of its size per character
  // on average; 4 % of the width is left free at each side.
  constexpr int kFont = 11;
  constexpr double kCharWidth = 0.68;
  const double budget = 0.92 * width;
  int font = kFont;
  if (chars > 0 && static_cast<double>(chars) * kCharWidth * kFont > budget) {
    font = std::max(7, static_cast<int>(budget / (static_cast<double>(chars) * kCharWidth)));
  }
  std::string out = "set title ' '\n";  // the room a title takes above the plot
  out += "set label 1001 " + gnuplot_quote(title) + " at screen 0.5, screen 1 offset 0, -1.3 center front noenhanced";
  if (font != kFont) out += " font '," + std::to_string(font) + "'";
  return out + "\n";
}

std::string gnuplot_quote(std::string_view text) {
  // Inside '...' gnuplot substitutes nothing, as long as no quote character
  // of any kind comes into the string: its scanner mishandles runs of doubled
  // quotes, and after a quote joined in as the constant "'" it takes the rest
  // of the line for unquoted and expands @macros there (GPVAL_PWD, the
  // working folder's name, would then be pasted into the command line). So a
  // quote is drawn as the typographic apostrophe U+2019 and never reaches
  // gnuplot's parser.
  const std::string printable = printable_line(text);
  std::string q = "'";
  for (const char c : printable) {
    if (c == '\'') {
      q += "\xE2\x80\x99";
    } else {
      q += c;
    }
  }
  return q + "'";
}

std::string detail::number(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

std::string detail::gnuplot_terminal(const PlotOptions& options, bool png) {
  std::ostringstream gp;
  gp << "set encoding utf8\n";
  gp << "set terminal " << (png ? "pngcairo" : "svg") << " size " << options.width << "," << options.height
     << " enhanced font 'sans,11' background rgb 'white'\n";
  gp << "set output\n";  // standard output: a memory file of ours
  return gp.str();
}

namespace {

/// The frame's lower and upper bound for one axis: the automatic ones
/// (NaN: none) overridden by the options' bounds. "*" where neither is
/// known, or where an automatic bound would cross a given one.
std::string range_text(double lo, double hi, const std::optional<double>& given_lo,
                       const std::optional<double>& given_hi) {
  if (given_lo) lo = *given_lo;
  if (given_hi) hi = *given_hi;
  if (std::isfinite(lo) && std::isfinite(hi) && !(lo < hi)) {
    if (!given_lo) lo = NAN;
    if (!given_hi) hi = NAN;
  }
  std::ostringstream out;
  out.precision(10);
  out << "[";
  if (std::isfinite(lo)) out << lo; else out << "*";
  out << ":";
  if (std::isfinite(hi)) out << hi; else out << "*";
  out << "]";
  return out.str();
}

/// The points of `s` as runs of stable and unstable parts: the datablock
/// lines of each kind, runs separated by a "nan nan" line (a gap in the
/// line). A point where the kind changes is in both runs, so that the line
/// is continuous. An edge between two points is unstable when its later
/// point is (read_curve_table gives a located stability point the kind of
/// the run it ends).
void stable_runs(const PlotSeries& s, std::ostringstream& stable, std::ostringstream& unstable,
                 bool& any_stable, bool& any_unstable) {
  any_stable = any_unstable = false;
  const auto& p = s.points;
  auto is_stable = [&](std::size_t i) { return s.stable.size() != p.size() || s.stable[i]; };
  if (p.size() == 1) {
    (is_stable(0) ? stable : unstable) << p[0].first << " " << p[0].second << "\n";
    (is_stable(0) ? any_stable : any_unstable) = true;
    return;
  }
  int current = -1;  // kind of the run being written: 1 stable, 0 unstable
  for (std::size_t i = 1; i < p.size(); ++i) {
    const int kind = is_stable(i) ? 1 : 0;
    std::ostringstream& out = kind ? stable : unstable;
    bool& any = kind ? any_stable : any_unstable;
    if (kind != current) {
      if (any) out << "nan nan\n";
      out << p[i - 1].first << " " << p[i - 1].second << "\n";
      any = true;
      current = kind;
    }
    out << p[i].first << " " << p[i].second << "\n";
  }
}

/// Many curves of one study: a colour gradient over the varied value and a
/// colour bar, instead of a legend entry each.
bool gradient_of(const CurveTable& table) {
  return !table.colour_key.empty() && table.series.size() > PlotLimits::max_legend_curves &&
         std::all_of(table.series.begin(), table.series.end(),
                     [](const PlotSeries& s) { return std::isfinite(s.colour_value); });
}

/// The legend entries, and what every curve shares, which goes into the title.
struct Legend {
  std::vector<std::string> entries;
  std::string shared;
  std::size_t longest = 0;
};

/// Legend entries say what tells the curves apart: a part every entry starts
/// with (the manoeuvre of a study, "u = 20 m/s, ") moves into the title.
Legend legend_of(const CurveTable& table, const PlotOptions& options, bool gradient) {
  Legend legend;
  std::vector<std::string>& entries = legend.entries;
  for (const PlotSeries& s : table.series) entries.push_back(s.title);
  if (entries.size() > 1 && options.title.empty()) {  // a title given keeps the entries whole
    const std::size_t cut = entries[0].find(", ");
    const std::string head = cut == std::string::npos ? std::string() : entries[0].substr(0, cut + 2);
    const bool all = !head.empty() && std::all_of(entries.begin(), entries.end(), [&](const std::string& e) {
      return e.size() > head.size() && e.compare(0, head.size(), head) == 0;
    });
    if (all) {
      legend.shared = head.substr(0, cut);
      for (std::string& e : entries) e.erase(0, head.size());
    }
  }
  if (gradient && legend.shared.empty() && options.title.empty()) {
    // No entries: a manoeuvre the curves share still belongs in the title.
    const std::string first = table.series.front().name.substr(0, table.series.front().name.find(", "));
    const bool same = std::all_of(table.series.begin(), table.series.end(), [&](const PlotSeries& s) {
      return s.name.compare(0, first.size(), first) == 0 &&
             (s.name.size() == first.size() || s.name.compare(first.size(), 2, ", ") == 0);
    });
    if (same && first.rfind("curve ", 0) != 0) legend.shared = first;
  }
  for (const std::string& e : entries) legend.longest = std::max(legend.longest, e.size());
  return legend;
}

/// The title: the options', or the quantity, the model and what the curves share.
std::string title_of(const CurveTable& table, const PlotOptions& options, const std::string& shared) {
  std::string title = options.title;
  if (!title.empty()) return title;
  // The axis label without its enhanced-text markup (M_{z2} -> Mz2): the title is not enhanced.
  auto plain = [](const std::string& label, bool enhanced) { return enhanced ? plain_text(label) : label; };
  if (table.y_column == "delta_minus_l_rho" && table.x_column == "ay") {
    title = "Handling diagram";
  } else if (table.y_column == "understeer_gradient") {
    title = "Understeer gradient K [deg/g]";
  } else {
    title = plain(table.y_label, table.y_enhanced);
  }
  if (table.metrics) title += " against " + table.x_column;
  std::string what = table.model;
  if (!shared.empty()) what += (what.empty() ? "" : ", ") + shared;
  if (!what.empty()) title += ": " + what;
  return title;
}

/// The axis labels, and the key or the colour bar.
std::string labels_and_key(const CurveTable& table, const Legend& legend, bool gradient) {
  std::ostringstream gp;
  // Labels are enhanced text (M_{z2}) only when they are ours.
  auto enhanced = [](const std::string& label, bool flag) {
    return flag && label.find("(SI units)") == std::string::npos;
  };
  gp << "set xlabel " << gnuplot_quote(table.x_label) << (enhanced(table.x_label, table.x_enhanced) ? "" : " noenhanced")
     << "\n";
  gp << "set ylabel " << gnuplot_quote(table.y_label) << (enhanced(table.y_label, table.y_enhanced) ? "" : " noenhanced")
     << "\n";
  gp << "set grid\n";
  if (gradient) {
    double lo = INFINITY, hi = -INFINITY;
    for (const PlotSeries& s : table.series) {
      lo = std::min(lo, s.colour_value);
      hi = std::max(hi, s.colour_value);
    }
    if (!(lo < hi)) hi = lo + 1.0;
    // Dark blue over teal and green to a dark yellow: every colour legible on white.
    gp << "set palette defined (0 '#30123b', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#b8a000')\n";
    gp.precision(10);
    gp << "set cbrange [" << lo << ":" << hi << "]\n";
    gp << "set cblabel " << gnuplot_quote(table.colour_key) << " noenhanced\n";
    gp << "set colorbox vertical user origin graph 1.02, 0 size graph 0.03, 1\n";
    gp << "set rmargin 14\n";
    // The key keeps only the markers and line kinds; the colour bar names the curves.
    gp << "set key below box\n";
  } else {
    // Many or long entries go under the plot, so that the data keep the width.
    gp << "set key " << (legend.entries.size() > 6 || legend.longest > 28 ? "below box" : "outside right top box")
       << "\n";
  }
  return gp.str();
}

/// The frame: the curves up to their folds (past a fold a curve runs far off,
/// a drift with counter-steer, and would squash the part people read), the
/// options' bounds winning.
std::string frame_of(const CurveTable& table, const PlotOptions& options) {
  double lo = INFINITY, hi = -INFINITY, xmax = -INFINITY, xmin = INFINITY;
  for (const PlotSeries& s : table.series) {
    const std::size_t n = s.before_fold ? s.before_fold : s.points.size();
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      xmin = std::min(xmin, s.points[i].first);
      xmax = std::max(xmax, s.points[i].first);
      if (i < n) {
        lo = std::min(lo, s.points[i].second);
        hi = std::max(hi, s.points[i].second);
      }
    }
  }
  if (table.y_column == "understeer_gradient") {
    // K grows without bound towards each fold (and the continuation puts
    // many points there): frame the finite part, the points farther than 5 %
    // of the fold's abscissa from it.
    double klo = INFINITY, khi = -INFINITY;
    for (const PlotSeries& s : table.series) {
      const std::size_t n = s.before_fold ? s.before_fold : s.points.size();
      for (std::size_t i = 0; i < n; ++i) {
        if (std::isfinite(s.fold_x) && std::abs(s.points[i].first - s.fold_x) <= 0.05 * std::abs(s.fold_x)) continue;
        klo = std::min(klo, s.points[i].second);
        khi = std::max(khi, s.points[i].second);
      }
    }
    if (klo <= khi) {
      lo = klo;
      hi = khi;
    }
  }
  std::string gp;
  double ylo = NAN, yhi = NAN;
  if (std::isfinite(lo) && std::isfinite(hi)) {
    const double pad = std::max(0.25 * (hi - lo), 1e-9 + 1e-6 * std::max(std::abs(lo), std::abs(hi)));
    ylo = lo - pad;
    yhi = hi + pad;
  }
  gp += "set yrange " + range_text(ylo, yhi, options.y_min, options.y_max) + "\n";
  double xlo = NAN, xhi = NAN;
  if (table.x_column == "ay" && std::isfinite(xmin) && xmin >= 0.0 && xmax > 0.0) {
    xlo = 0.0;
    xhi = 1.05 * xmax;
  }
  if (std::isfinite(xlo) || options.x_min || options.x_max) {
    gp += "set xrange " + range_text(xlo, xhi, options.x_min, options.x_max) + "\n";
  }
  return gp;
}

/// The data: per curve its stable and unstable runs ($c<i>, $u<i>), then the
/// folds, stability changes and clutch switches.
std::string datablocks(const CurveTable& table, std::vector<bool>& has_stable, std::vector<bool>& has_unstable) {
  std::ostringstream gp;
  gp.precision(10);
  has_stable.assign(table.series.size(), false);
  has_unstable.assign(table.series.size(), false);
  for (std::size_t i = 0; i < table.series.size(); ++i) {
    std::ostringstream stable, unstable;
    stable.precision(10);
    unstable.precision(10);
    bool any_stable = false, any_unstable = false;
    stable_runs(table.series[i], stable, unstable, any_stable, any_unstable);
    has_stable[i] = any_stable;
    has_unstable[i] = any_unstable;
    if (any_stable) gp << "$c" << i << " << EOD\n" << stable.str() << "EOD\n";
    if (any_unstable) gp << "$u" << i << " << EOD\n" << unstable.str() << "EOD\n";
  }
  auto datablock = [&](const char* name, const std::vector<std::pair<double, double>>& points) {
    if (points.empty()) return;
    gp << "$" << name << " << EOD\n";
    for (const auto& [x, v] : points) gp << x << " " << v << "\n";
    gp << "EOD\n";
  };
  datablock("folds", table.folds);
  datablock("stability", table.stability);
  datablock("switches", table.switches);
  return gp.str();
}

/// The plot command: one colour per manoeuvre (or a gradient over the varied
/// value); linear tyres dashed, Magic Formula solid, the outer rear wheel's
/// spin dash-dotted; unstable parts thin and dotted in the curve's colour;
/// then the markers.
std::string plot_command(const CurveTable& table, const Legend& legend, bool gradient,
                         const std::vector<bool>& has_stable, const std::vector<bool>& has_unstable) {
  std::vector<std::string> bases;
  std::vector<std::string> colour(table.series.size());
  for (std::size_t i = 0; i < table.series.size(); ++i) {
    const PlotSeries& s = table.series[i];
    if (gradient) {
      std::ostringstream c;
      c.precision(10);
      c << "palette cb " << s.colour_value;
      colour[i] = c.str();
      continue;
    }
    auto it = std::find(bases.begin(), bases.end(), s.base);
    colour[i] = std::to_string(it - bases.begin() + 1);
    if (it == bases.end()) bases.push_back(s.base);
  }
  std::vector<std::string> items;
  for (std::size_t i = 0; i < table.series.size(); ++i) {
    const PlotSeries& s = table.series[i];
    const bool outer = s.wheel == "outer";
    const int dash = !has_stable[i] ? 3 : outer ? (s.dashed ? 5 : 4) : (s.dashed ? 2 : 1);
    const std::string name = (has_stable[i] ? "$c" : "$u") + std::to_string(i);
    std::string item = name + " using 1:2 with " + (s.marked ? "linespoints pt 7 ps 0.8" : "lines") + " lw " +
                       (has_stable[i] ? "2" : "1.2") + " lc " + colour[i] + " dt " + std::to_string(dash);
    item += gradient ? std::string(" notitle") : " title " + gnuplot_quote(legend.entries[i]) + " noenhanced";
    items.push_back(item);
  }
  bool unstable = false;
  for (std::size_t i = 0; i < table.series.size(); ++i) {
    if (!has_stable[i] || !has_unstable[i]) continue;
    unstable = true;
    items.push_back("$u" + std::to_string(i) + " using 1:2 with lines lw 1.2 lc " + colour[i] + " dt 3 notitle");
  }
  unstable = unstable || std::find(has_stable.begin(), has_stable.end(), false) != has_stable.end();
  if (unstable) items.push_back("keyentry with lines lw 1.2 dt 3 lc rgb 'black' title 'unstable (thin dotted)'");
  if (!table.folds.empty()) items.push_back("$folds using 1:2 with points pt 7 ps 1 lc rgb 'black' title 'fold'");
  if (!table.stability.empty()) {
    items.push_back("$stability using 1:2 with points pt 8 ps 1.2 lw 1.5 lc rgb 'black' title 'stability changes'");
  }
  if (!table.switches.empty()) {
    items.push_back("$switches using 1:2 with points pt 6 ps 1.6 lw 2 lc rgb 'black' title 'clutch sticks or slips'");
  }
  std::string gp = "plot ";
  for (std::size_t i = 0; i < items.size(); ++i) gp += (i ? ", \\\n     " : "") + items[i];
  return gp + "\nunset output\n";
}

}  // namespace

std::string gnuplot_script(const CurveTable& table, const PlotOptions& options, bool png) {
  const bool gradient = gradient_of(table);
  const Legend legend = legend_of(table, options, gradient);
  std::string gp = gnuplot_terminal(options, png);
  gp += gnuplot_title(title_of(table, options, legend.shared), options.width);
  gp += labels_and_key(table, legend, gradient);
  gp += frame_of(table, options);
  std::vector<bool> has_stable, has_unstable;
  gp += datablocks(table, has_stable, has_unstable);
  gp += plot_command(table, legend, gradient, has_stable, has_unstable);
  return gp;
}

}  // namespace cornering
