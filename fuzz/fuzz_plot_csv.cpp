// libFuzzer target: the CSV reader of `cornering plot` and the gnuplot script
// it builds, on arbitrary bytes.
//
// The input's first line is the ordinate (--y) and the title (--title),
// separated by a tab; the rest is the CSV. read_curve_table() may only throw
// PlotError(bad_input) with a one-line message. For a table it accepts, the
// script must hold no text where gnuplot could interpret it: outside the
// single-quoted strings there is no backquote (command substitution), no @
// (macro), no double quote but in the constant "'" that joins a quote in,
// no control character but the line ends, and every single-quoted string
// ends on its own line; every line of a datablock is two numbers.
#include <cornering/plot/plot.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

[[noreturn]] void crash(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_plot_csv: %s: %s\n", what, detail.c_str());
  std::abort();
}

bool two_numbers(const std::string& line) {
  char* end = nullptr;
  std::strtod(line.c_str(), &end);
  if (end == line.c_str() || *end != ' ') return false;
  const char* second = end + 1;
  std::strtod(second, &end);
  return end != second && *end == '\0';
}

void check_script(const std::string& script) {
  std::size_t at = 0;
  bool in_data = false;
  while (at < script.size()) {
    const std::size_t nl = script.find('\n', at);
    if (nl == std::string::npos) crash("the script does not end with a newline", script.substr(at, 200));
    const std::string line = script.substr(at, nl - at);
    at = nl + 1;
    if (in_data) {
      if (line == "EOD") {
        in_data = false;
      } else if (!two_numbers(line)) {
        crash("a datablock line is not two numbers", line);
      }
      continue;
    }
    if (line.size() > 5 && line[0] == '$' && line.compare(line.size() - 6, 6, "<< EOD") == 0) in_data = true;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7F) crash("a control character in the script", line);
      if (c == '\'') {
        quoted = !quoted;
        continue;
      }
      if (!quoted && (c == '`' || c == '@' || c == '"')) crash("interpretable text outside a single-quoted string", line);
    }
    if (quoted) crash("a single-quoted string is not closed on its line", line);
  }
  if (in_data) crash("a datablock is not closed", "");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nl = input.find('\n');
  const std::string_view first = nl == std::string_view::npos ? input : input.substr(0, nl);
  const std::string_view csv = nl == std::string_view::npos ? std::string_view() : input.substr(nl + 1);
  const std::size_t tab = first.find('\t');
  cornering::PlotOptions options;
  options.y = std::string(first.substr(0, tab));
  if (tab != std::string_view::npos) options.title = std::string(first.substr(tab + 1));
  if (options.y.empty()) options.y = "delta_minus_l_rho";
  // A yaw moment diagram or a g-g envelope (`cornering ymd`, `gg`): its reader
  // may only throw PlotError(bad_input) with a one-line message, and what it
  // accepts holds numbers only where it says so (the pictures quote every text).
  auto one_line = [](const cornering::PlotError& e) {
    const std::string m = e.what();
    if (e.kind() != cornering::PlotError::Kind::bad_input) crash("a reading error that is not bad_input", m);
    if (m.empty() || m.find('\n') != std::string::npos) crash("the message is not one line", m);
  };
  if (cornering::is_ymd_csv(csv)) {
    try {
      const cornering::YmdPanel p = cornering::read_ymd_panel(csv, options.title);
      for (const cornering::YmdPanelRow& r : p.rows) {
        if (!std::isfinite(r.beta) || !std::isfinite(r.delta)) crash("a ymd row without its angles", p.title);
        if (r.solved && (!std::isfinite(r.ay) || !std::isfinite(r.Cn))) crash("a solved ymd row without ay, Cn", p.title);
      }
    } catch (const cornering::PlotError& e) {
      one_line(e);
    }
    return 0;
  }
  if (cornering::is_gg_csv(csv)) {
    try {
      const cornering::GgPanel p = cornering::read_gg_panel(csv, options.title);
      if (p.curves.empty() || p.curves.size() > cornering::PlotLimits::max_curves) crash("a gg panel's size", p.label);
    } catch (const cornering::PlotError& e) {
      one_line(e);
    }
    return 0;
  }
  cornering::CurveTable table;
  try {
    table = cornering::read_curve_table(csv, options.y);
  } catch (const cornering::PlotError& e) {
    const std::string m = e.what();
    if (e.kind() != cornering::PlotError::Kind::bad_input) crash("a reading error that is not bad_input", m);
    if (m.empty() || m.find('\n') != std::string::npos) crash("the message is not one line", m);
    return 0;
  }
  if (table.series.empty() || table.series.size() > cornering::PlotLimits::max_curves) {
    crash("an accepted table with no curve or too many", std::to_string(table.series.size()));
  }
  for (const cornering::PlotSeries& s : table.series) {
    if (s.title.size() > cornering::PlotLimits::max_title_chars) crash("a legend entry over its bound", s.title);
  }
  check_script(cornering::gnuplot_script(table, options, size % 2 == 0));
  return 0;
}
