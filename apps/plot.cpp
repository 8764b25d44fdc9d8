// `cornering plot`: draw a curves CSV with gnuplot.
#include "commands.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

namespace cornering::cli {

void plot_or_fail(const std::string& csv_text, const std::string& output, const PlotOptions& options) {
  try {
    PlotOptions o = options;
    if (!o.cancel) o.cancel = &interrupt_flag();
    plot_curves(csv_text, output, o);
  } catch (const PlotError& e) {
    switch (e.kind()) {
      case PlotError::Kind::bad_input: throw Failure(kUsageError, e.what());
      case PlotError::Kind::interrupted: throw Failure(kInterrupted, e.what());
      default: throw Failure(kIoError, e.what());
    }
  }
}

void plot_table_or_fail(const CurveTable& table, const std::string& output, const PlotOptions& options) {
  try {
    PlotOptions o = options;
    if (!o.cancel) o.cancel = &interrupt_flag();
    plot_table(table, output, o);
  } catch (const PlotError& e) {
    switch (e.kind()) {
      case PlotError::Kind::bad_input: throw Failure(kUsageError, e.what());
      case PlotError::Kind::interrupted: throw Failure(kInterrupted, e.what());
      default: throw Failure(kIoError, e.what());
    }
  }
}

void plot_paper_figure(const std::string& csv_path, const std::string& file, const std::string& title) {
  // Figures 2, 6, 7: handling diagrams; 8, 9: Mz2; 3: xi and Mz2; 4, 5: both.
  auto starts = [&](const char* prefix) { return file.rfind(prefix, 0) == 0; };
  std::vector<std::string> views;
  if (starts("fig3")) {
    views = {"xi", "Mz2"};
  } else if (starts("fig4") || starts("fig5")) {
    views = {"delta_minus_l_rho", "Mz2"};
  } else if (starts("fig8") || starts("fig9")) {
    views = {"Mz2"};
  } else {
    views = {"delta_minus_l_rho"};
  }
  const std::string csv = read_text_file(csv_path);
  const std::string stem = csv_path.substr(0, csv_path.size() - 4);
  for (std::size_t i = 0; i < views.size(); ++i) {
    PlotOptions o;
    o.title = title;
    o.y = views[i];
    const std::string svg = stem + (i == 0 ? "" : "_" + views[i]) + ".svg";
    plot_or_fail(csv, svg, o);
    std::cerr << svg << "\n";
  }
}

namespace {

/// A CSV to draw; a shard of a study is not one (its rows are a slice and
/// its first line is the shard's): it is merged first.
std::string read_plot_input(const std::string& path) {
  std::string text = read_text_file(path);
  if (text.rfind("#cornering-shard ", 0) == 0) {
    throw Failure(kUsageError, printable_line(path) +
                                   " is one shard of a study (--shard K/N), not a whole CSV: join the shards with "
                                   "`cornering merge SHARD... -o FILE.csv` and draw that file");
  }
  return text;
}

struct PlotArgs {
  std::vector<std::string> inputs;
  std::vector<std::string> labels;
  std::string output;
  std::string y = "delta_minus_l_rho";
  std::string x = "ay";
  std::string xrange, yrange;
  std::string title;
};

/// `A:B`, either bound empty (`:5`, `2:`), into `lo` and `hi`; a usage error
/// naming `option` and what it expects otherwise.
void parse_range(const std::string& option, const std::string& text, std::optional<double>& lo,
                 std::optional<double>& hi) {
  const std::string expected = option + ": expected A:B with numbers A < B, either may be empty (e.g. 0:8 or :5), got \"" +
                               printable_line(text) + "\"";
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) throw Failure(kUsageError, expected);
  auto bound = [&](const std::string& part, std::optional<double>& out) {
    if (part.empty()) return;
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (end != part.c_str() + part.size() || !std::isfinite(x)) throw Failure(kUsageError, expected);
    out = x;
  };
  bound(text.substr(0, colon), lo);
  bound(text.substr(colon + 1), hi);
  if (lo && hi && !(*lo < *hi)) throw Failure(kUsageError, expected);
}

/// The panels of every input, each of the first one's kind (`is`), read by
/// `read(text, index, label)`; a file of another kind or a bad one is a usage
/// error naming it.
template <class Panel, class Read>
std::vector<Panel> read_panels(const PlotArgs& args, const std::string& first, bool (*is)(std::string_view),
                               const char* kind, Read&& read) {
  std::vector<Panel> panels;
  for (std::size_t i = 0; i < args.inputs.size(); ++i) {
    const std::string& in = args.inputs[i];
    try {
      const std::string text = i == 0 ? first : read_plot_input(in);
      if (!is(text)) throw PlotError(PlotError::Kind::bad_input, std::string("is not ") + kind + " like the first file");
      const std::string label = args.labels.empty() ? in.substr(in.find_last_of('/') + 1) : args.labels[i];
      panels.push_back(read(text, i, label));
    } catch (const PlotError& e) {
      throw Failure(kUsageError, printable_line(in) + ": " + e.what());
    }
  }
  return panels;
}

/// Runs `draw` (a picture of panels), mapping PlotError to exit codes.
template <class Draw>
void draw_or_fail(Draw&& draw, PlotOptions& o) {
  try {
    o.cancel = &interrupt_flag();
    draw();
  } catch (const PlotError& e) {
    throw Failure(e.kind() == PlotError::Kind::bad_input     ? kUsageError
                  : e.kind() == PlotError::Kind::interrupted ? kInterrupted
                                                             : kIoError,
                  e.what());
  }
}

}  // namespace

Command add_plot(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* sub = app.add_subcommand(
      "plot", "Draw the curves of a sweep or paper CSV, or yaw moment diagrams of `cornering ymd` (gnuplot): PNG or SVG");
  sub->add_option("curves", args->inputs,
                  "CSV written by `cornering sweep` or `cornering paper` (several files draw into one picture), or by "
                  "`cornering ymd` (several files side by side)")
      ->required()
      ->type_name("CURVES.csv ...");
  sub->add_option("-o,--output", args->output, "Picture to write: FILE.png or FILE.svg")->required()->type_name("FILE");
  sub->add_option("--y", args->y,
                  "Ordinate: delta_minus_l_rho (handling diagram, deg), Mz2 (N m), xi (both rear wheels where they "
                  "differ), understeer_gradient (deg/g, g = 9.81 m/s^2), beta (deg), any numeric column, or a metric "
                  "of a metrics CSV (ay_limit, ...)")
      ->default_str("delta_minus_l_rho")
      ->type_name("COLUMN");
  sub->add_option("--x", args->x,
                  "Abscissa: ay (default), any numeric column, or for a metrics CSV the varied key to draw against")
      ->default_str("ay")
      ->type_name("COLUMN");
  sub->add_option("--xrange", args->xrange, "Frame of the abscissa, A:B; either bound may be empty (:8)")
      ->type_name("A:B");
  sub->add_option("--yrange", args->yrange, "Frame of the ordinate, A:B; either bound may be empty (-1:)")
      ->type_name("A:B");
  sub->add_option("--title", args->title, "Title; default: from the quantity drawn")->type_name("TEXT");
  sub->add_option("--label", args->labels,
                  "With several files: what each is, in the legend, one per file (default: the file names)")
      ->delimiter(',')
      ->type_name("TEXT[,...]");
  return [args]() -> int {
    std::vector<NamedFile> ins;
    for (const std::string& in : args->inputs) ins.push_back({"CSV", in});
    check_distinct_files(ins, {{"-o", args->output}});
    if (!args->labels.empty() && args->labels.size() != args->inputs.size()) {
      throw Failure(kUsageError, "--label: expected one label per CSV file (" + std::to_string(args->inputs.size()) +
                                     "), got " + std::to_string(args->labels.size()));
    }
    try {
      check_plot_output(args->output);
    } catch (const PlotError& e) {
      throw Failure(e.kind() == PlotError::Kind::bad_input ? kUsageError : kIoError, e.what());
    }
    PlotOptions o;
    o.y = args->y;
    o.x = args->x;
    o.title = args->title;
    if (!args->xrange.empty()) parse_range("--xrange", args->xrange, o.x_min, o.x_max);
    if (!args->yrange.empty()) parse_range("--yrange", args->yrange, o.y_min, o.y_max);
    // Yaw moment diagrams (`cornering ymd`): side by side, one panel per file.
    const std::string first = read_plot_input(args->inputs[0]);
    // Yaw moment diagrams (`cornering ymd`, side by side) and g-g envelopes
    // (`cornering gg`, overlaid): every file of the first one's kind.
    if (is_ymd_csv(first)) {
      const std::vector<YmdPanel> panels = read_panels<YmdPanel>(
          *args, first, is_ymd_csv, "a yaw moment diagram",
          [&](const std::string& text, std::size_t i, const std::string&) {
            return read_ymd_panel(text, args->labels.empty() ? "" : args->labels[i]);
          });
      if (args->inputs.size() > 1 && o.title.empty()) o.title = "Yaw moment diagrams";
      draw_or_fail([&] { plot_ymd_panels(panels, args->output, o); }, o);
      return kOk;
    }
    if (is_gg_csv(first)) {
      const std::vector<GgPanel> panels = read_panels<GgPanel>(
          *args, first, is_gg_csv, "a g-g envelope", [&](const std::string& text, std::size_t, const std::string& label) {
            return read_gg_panel(text, args->inputs.size() > 1 || !args->labels.empty() ? label : "");
          });
      draw_or_fail([&] { plot_gg_panels(panels, args->output, o); }, o);
      return kOk;
    }
    if (args->inputs.size() == 1 && args->labels.empty()) {
      plot_or_fail(first, args->output, o);
      return kOk;
    }
    CurveTable table;
    for (std::size_t i = 0; i < args->inputs.size(); ++i) {
      const std::string& in = args->inputs[i];
      std::string label = args->labels.empty() ? in.substr(in.find_last_of('/') + 1) : args->labels[i];
      try {
        CurveTable t = read_curve_table(read_plot_input(in), o.y, o.x);
        append_curve_table(table, std::move(t), label);
      } catch (const PlotError& e) {
        throw Failure(kUsageError, printable_line(in) + ": " + e.what());
      }
    }
    plot_table_or_fail(table, args->output, o);
    return kOk;
  };
}

}  // namespace cornering::cli
