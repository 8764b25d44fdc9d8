#include "cornering/plot.hpp"

#include "cornering/manoeuvre.hpp"
#include "cornering/output.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace cornering {

namespace {

constexpr double kDeg = degrees_from_radians(1.0);

struct Axis {
  std::string column;
  std::string label;
  double scale = 1.0;
};

Axis ordinate(const std::string& y) {
  if (y == "delta_minus_l_rho") return {y, "δ − l/R [deg]", kDeg};
  if (y == "Mz2") return {y, "yaw moment of the rear longitudinal forces M_{z2} [N m]", 1.0};
  if (y == "xi") return {"xi21", "rear axle spin ξ [-] (left wheel)", 1.0};
  if (y == "understeer_gradient") return {y, "understeer gradient K [deg/(m/s^2)]", kDeg};
  if (y == "beta") return {y, "sideslip angle β [deg]", kDeg};
  for (const char* angle : {"delta", "alpha1", "alpha2"}) {
    if (y == angle) return {y, y + " [deg]", kDeg};
  }
  return {y, y + " (SI units)", 1.0};
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

struct Series {
  std::string title;
  std::string base;  // the manoeuvre label: curves of different tyres share a colour
  std::string tyre;
  std::vector<std::pair<double, double>> points;
  std::size_t before_fold = 0;  // points up to and with the first fold
};

std::string held_label(const std::string& manoeuvre, double held) {
  char buffer[64];
  if (manoeuvre == "speed") {
    std::snprintf(buffer, sizeof buffer, "u = %g m/s", held);
  } else if (manoeuvre == "steer") {
    std::snprintf(buffer, sizeof buffer, "δ = %g deg", held * kDeg);
  } else if (manoeuvre == "radius") {
    std::snprintf(buffer, sizeof buffer, "R = %g m", held);
  } else {
    std::snprintf(buffer, sizeof buffer, "%s %g", manoeuvre.c_str(), held);
  }
  return buffer;
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

bool parse_double(const std::string& text, double& x) {
  if (text.empty()) return false;
  char* end = nullptr;
  x = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(x);
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

/// Runs gnuplot on a script file; returns its exit status, stderr in `log`.
int run_gnuplot(const std::string& script, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program = "gnuplot";
  char* argv[] = {program.data(), const_cast<char*>(script.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    if (rc == ENOENT) {
      throw PlotError(PlotError::Kind::gnuplot_missing,
                      "gnuplot is not installed (on Debian: apt-get install gnuplot-nox); the CSV is unaffected");
    }
    throw PlotError(PlotError::Kind::gnuplot_failed, std::string("cannot start gnuplot: ") + std::strerror(rc));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw PlotError(PlotError::Kind::gnuplot_failed, "lost the gnuplot process");
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

void check_plot_output(const std::string& output) {
  const std::string ext = lower_extension(output);
  if (ext != ".png" && ext != ".svg") {
    throw PlotError(PlotError::Kind::bad_input, output + ": the picture must be a .png or .svg file");
  }
  try {
    check_output_path(output);
  } catch (const OutputError& e) {
    throw PlotError(PlotError::Kind::io, e.what());
  }
}

void plot_curves(const std::string& csv_text, const std::string& output, const PlotOptions& options) {
  check_plot_output(output);
  const std::string ext = lower_extension(output);
  if (options.width < 100 || options.height < 100 || options.width > 10000 || options.height > 10000) {
    throw PlotError(PlotError::Kind::bad_input, "the picture size must be between 100 and 10000");
  }
  std::istringstream in(csv_text);
  std::string line;
  if (!std::getline(in, line)) throw PlotError(PlotError::Kind::bad_input, "the CSV is empty");
  const std::vector<std::string> header = split(line);
  auto column = [&](const std::string& name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const Axis y = ordinate(options.y);
  const int c_curve = column("curve"), c_ay = column("ay"), c_y = column(y.column);
  for (const auto& [index, name] : {std::pair<int, std::string>{c_curve, "curve"}, {c_ay, "ay"}, {c_y, y.column}}) {
    if (index < 0) {
      throw PlotError(PlotError::Kind::bad_input,
                      "the CSV has no column \"" + name + "\"; plot reads the curves of `cornering sweep` or `paper`");
    }
  }
  const int c_point = column("point"), c_man = column("manoeuvre"), c_held = column("held"), c_tyre = column("tyre");
  // Study columns: whatever follows `point`, but the tyre.
  std::vector<int> c_study;
  if (c_point >= 0) {
    for (int i = c_point + 1; i < static_cast<int>(header.size()); ++i) {
      if (i != c_tyre) c_study.push_back(i);
    }
  }

  std::map<long, Series> curves;
  std::vector<long> order;
  std::vector<std::pair<double, double>> folds;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != header.size()) {
      throw PlotError(PlotError::Kind::bad_input, "CSV row " + std::to_string(row) + " has " +
                                                      std::to_string(f.size()) + " fields, the header " +
                                                      std::to_string(header.size()));
    }
    double id = 0, ay = 0, value = 0;
    if (!parse_double(f[c_curve], id) || !parse_double(f[c_ay], ay)) {
      throw PlotError(PlotError::Kind::bad_input, "CSV row " + std::to_string(row) + ": curve and ay must be numbers");
    }
    const long key = static_cast<long>(id);
    if (!curves.count(key)) {
      order.push_back(key);
      Series s;
      double held = 0;
      if (c_man >= 0 && c_held >= 0 && parse_double(f[c_held], held)) s.title = held_label(f[c_man], held);
      if (s.title.empty()) s.title = "curve " + std::to_string(key);
      for (int c : c_study) s.title += ", " + header[c] + " = " + f[c];
      s.base = s.title;
      if (c_tyre >= 0) {
        s.tyre = f[c_tyre];
        s.title += " (" + f[c_tyre] + ")";
      }
      curves[key] = s;
    }
    Series& s = curves[key];
    const bool fold = c_point >= 0 && f[c_point] == "fold";
    if (!parse_double(f[c_y], value)) {  // e.g. the understeer gradient at a fold
      if (fold && s.before_fold == 0) s.before_fold = s.points.size();
      continue;
    }
    s.points.emplace_back(ay, value * y.scale);
    if (fold) {
      folds.emplace_back(ay, value * y.scale);
      if (s.before_fold == 0) s.before_fold = s.points.size();
    }
  }
  if (curves.empty()) throw PlotError(PlotError::Kind::bad_input, "the CSV holds no curve");
  std::size_t numbers = 0;
  for (const auto& [id, series] : curves) numbers += series.points.size();
  if (numbers == 0) {
    throw PlotError(PlotError::Kind::bad_input, "the column \"" + y.column + "\" holds no number to draw");
  }
  const std::filesystem::path out(output);
  const std::string folder = out.parent_path().empty() ? "." : out.parent_path().string();
  const std::string stem = folder + "/." + out.filename().string() + ".tmp." + std::to_string(::getpid());
  const std::string picture = stem + ext;
  const std::string script = stem + ".gp";
  const std::string log = stem + ".log";
  struct Cleanup {
    std::vector<std::string> files;
    ~Cleanup() {
      for (const std::string& f : files) std::remove(f.c_str());
    }
  } cleanup{{picture, script, log}};

  std::ostringstream gp;
  gp << "set encoding utf8\n";
  if (ext == ".png") {
    gp << "set terminal pngcairo size " << options.width << "," << options.height << " enhanced font 'sans,11'\n";
  } else {
    gp << "set terminal svg size " << options.width << "," << options.height << " enhanced font 'sans,11'\n";
  }
  gp << "set output " << quoted(picture) << "\n";
  std::string title = options.title;
  if (title.empty()) title = y.column == "delta_minus_l_rho" ? "Handling diagram" : y.label;
  gp << "set title " << quoted(title) << " noenhanced\n";
  gp << "set xlabel \"lateral acceleration a_y [m/s^2]\"\n";
  gp << "set ylabel " << quoted(y.label) << "\n";
  gp << "set grid\nset key outside right top box\n";
  // Frame the curves up to their folds: past a fold a curve runs far off (a
  // drift with counter-steer) and would squash the part people read.
  double lo = INFINITY, hi = -INFINITY, xmax = -INFINITY, xmin = INFINITY;
  for (const auto& [id, s] : curves) {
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
  if (std::isfinite(lo) && std::isfinite(hi)) {
    const double pad = std::max(0.25 * (hi - lo), 1e-9 + 1e-6 * std::max(std::abs(lo), std::abs(hi)));
    gp << "set yrange [" << lo - pad << ":" << hi + pad << "]\n";
  }
  if (std::isfinite(xmin) && xmin >= 0.0 && xmax > 0.0) gp << "set xrange [0:" << 1.05 * xmax << "]\n";
  gp.precision(10);
  for (std::size_t i = 0; i < order.size(); ++i) {
    gp << "$c" << i << " << EOD\n";
    for (const auto& [x, v] : curves[order[i]].points) gp << x << " " << v << "\n";
    gp << "EOD\n";
  }
  if (!folds.empty()) {
    gp << "$folds << EOD\n";
    for (const auto& [x, v] : folds) gp << x << " " << v << "\n";
    gp << "EOD\n";
  }
  // One colour per manoeuvre; linear tyres dashed, Magic Formula solid.
  std::vector<std::string> bases;
  gp << "plot ";
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Series& s = curves[order[i]];
    auto it = std::find(bases.begin(), bases.end(), s.base);
    const std::size_t colour = static_cast<std::size_t>(it - bases.begin());
    if (it == bases.end()) bases.push_back(s.base);
    const bool dashed = s.tyre.rfind("linear", 0) == 0;
    gp << (i ? ", \\\n     " : "") << "$c" << i << " using 1:2 with lines lw 2 lc " << colour + 1 << " dt "
       << (dashed ? 2 : 1) << " title " << quoted(s.title) << " noenhanced";
  }
  if (!folds.empty()) gp << ", \\\n     $folds using 1:2 with points pt 7 ps 1.3 lc rgb 'black' title 'fold'";
  gp << "\nunset output\n";
  {
    std::ofstream f(script, std::ios::binary);
    f << gp.str();
    if (!f) throw PlotError(PlotError::Kind::io, "cannot write the gnuplot script " + script);
  }
  const int status = run_gnuplot(script, log);
  std::ifstream log_in(log);
  std::string messages((std::istreambuf_iterator<char>(log_in)), std::istreambuf_iterator<char>());
  if (status != 0) {
    if (messages.size() > 600) messages = messages.substr(0, 600) + "...";
    throw PlotError(PlotError::Kind::gnuplot_failed, "gnuplot failed (exit " + std::to_string(status) + "): " + messages);
  }
  std::error_code ec;
  if (!std::filesystem::exists(picture, ec) || std::filesystem::file_size(picture, ec) == 0) {
    throw PlotError(PlotError::Kind::gnuplot_failed, "gnuplot wrote no picture: " + messages);
  }
  if (std::rename(picture.c_str(), output.c_str()) != 0) {
    throw PlotError(PlotError::Kind::io, "cannot write " + output + ": " + std::strerror(errno));
  }
}

}  // namespace cornering
