#include "cornering/plot.hpp"

#include "cornering/manoeuvre.hpp"
#include "cornering/output.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <sstream>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace cornering {

namespace {

constexpr double kDegPerRad = degrees_from_radians(1.0);

struct Axis {
  std::string column;
  std::string label;
  double scale = 1.0;
};

Axis ordinate(const std::string& y) {
  if (y == "delta_minus_l_rho") return {y, "δ − l/R [deg]", kDegPerRad};
  if (y == "Mz2") return {y, "yaw moment of the rear longitudinal forces M_{z2} [N m]", 1.0};
  if (y == "xi") return {"xi21", "rear axle spin ξ [-] (left wheel)", 1.0};
  if (y == "understeer_gradient") return {y, "understeer gradient K [deg/(m/s^2)]", kDegPerRad};
  if (y == "beta") return {y, "sideslip angle β [deg]", kDegPerRad};
  for (const char* angle : {"delta", "alpha1", "alpha2"}) {
    if (y == angle) return {y, y + " [deg]", kDegPerRad};
  }
  return {y, y + " (SI units)", 1.0};
}

[[noreturn]] void bad_input(const std::string& message) { throw PlotError(PlotError::Kind::bad_input, message); }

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

std::string held_label(const std::string& manoeuvre, double held) {
  char buffer[64];
  if (manoeuvre == "speed") {
    std::snprintf(buffer, sizeof buffer, "u = %g m/s", held);
  } else if (manoeuvre == "steer") {
    std::snprintf(buffer, sizeof buffer, "δ = %g deg", held * kDegPerRad);
  } else if (manoeuvre == "radius") {
    std::snprintf(buffer, sizeof buffer, "R = %g m", held);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.40s %g", manoeuvre.c_str(), held);
  }
  return buffer;
}

/// At most `limit` (> 3) bytes, cut at a UTF-8 character boundary and marked "...".
std::string bounded_to(std::string s, std::size_t limit) {
  if (s.size() <= limit) return s;
  std::size_t cut = limit - 3;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return s.substr(0, cut) + "...";
}

/// At most PlotLimits::max_title_chars bytes, cut at a UTF-8 character boundary.
std::string bounded_title(std::string s) { return bounded_to(std::move(s), PlotLimits::max_title_chars); }

std::string lower_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

/// An anonymous in-memory file (no name anywhere, nothing to clean up).
class MemoryFile {
 public:
  MemoryFile() : fd_(::memfd_create("cornering-plot", MFD_CLOEXEC)) {
    if (fd_ < 0) throw PlotError(PlotError::Kind::io, std::string("cannot create a memory file: ") + std::strerror(errno));
  }
  ~MemoryFile() { ::close(fd_); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  int fd() const { return fd_; }

  void write_all(const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw PlotError(PlotError::Kind::io, std::string("cannot write the gnuplot script: ") + std::strerror(errno));
      }
      done += static_cast<std::size_t>(n);
    }
    ::lseek(fd_, 0, SEEK_SET);
  }
  /// The whole content, at most `limit` bytes (the rest is dropped).
  std::string read_all(std::size_t limit) const {
    std::string out;
    struct stat st {};
    if (::fstat(fd_, &st) != 0) return out;
    out.resize(std::min<std::size_t>(static_cast<std::size_t>(st.st_size), limit));
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::pread(fd_, &out[done], out.size() - done, static_cast<off_t>(done));
      if (n <= 0) {
        if (n < 0 && errno == EINTR) continue;
        break;
      }
      done += static_cast<std::size_t>(n);
    }
    out.resize(done);
    return out;
  }

 private:
  int fd_;
};

/// Runs gnuplot on `script`; the picture comes back in `picture`, its
/// messages in `messages`. Returns gnuplot's exit status (128 + signal).
int run_gnuplot(const std::string& script, const std::atomic<bool>* cancel, std::string& picture,
                std::string& messages) {
  MemoryFile in, out, err;
  in.write_all(script);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in.fd(), STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out.fd(), STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err.fd(), STDERR_FILENO);
  // gnuplot gets the default dispositions whatever ours are (SIGPIPE ignored, ...).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t defaults;
  sigemptyset(&defaults);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGXFSZ}) sigaddset(&defaults, s);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF);
  std::string program = "gnuplot";
  char* argv[] = {program.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, &attributes, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (rc != 0) {
    if (rc == ENOENT) {
      throw PlotError(PlotError::Kind::gnuplot_missing, "gnuplot is not installed (on Debian: apt-get install gnuplot-nox)");
    }
    throw PlotError(PlotError::Kind::gnuplot_failed, std::string("cannot start gnuplot: ") + std::strerror(rc));
  }
  int status = 0;
  bool stopped = false;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) throw PlotError(PlotError::Kind::gnuplot_failed, "lost the gnuplot process");
    if (cancel && cancel->load() && !stopped) {
      ::kill(pid, SIGTERM);
      stopped = true;
    }
    const timespec pause{0, 2'000'000};  // 2 ms: a picture takes about 100 ms
    ::nanosleep(&pause, nullptr);
  }
  if (stopped || (cancel && cancel->load())) {
    throw PlotError(PlotError::Kind::interrupted, "interrupted while gnuplot was drawing; no picture was written");
  }
  picture = out.read_all(std::size_t{1} << 30);
  messages = err.read_all(4096);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

/// A whole picture: a PNG that ends with its IEND chunk, an SVG that ends with </svg>.
bool complete_picture(const std::string& bytes, const std::string& ext) {
  if (ext == ".png") {
    static const char png_signature[] = "\x89PNG\r\n\x1a\n";
    static const char iend[] = "\0\0\0\0IEND\xae\x42\x60\x82";
    return bytes.size() > 8 + 12 && bytes.compare(0, 8, png_signature, 8) == 0 &&
           bytes.compare(bytes.size() - 12, 12, iend, 12) == 0;
  }
  std::size_t end = bytes.size();
  while (end > 0 && std::isspace(static_cast<unsigned char>(bytes[end - 1]))) --end;
  return end >= 6 && bytes.compare(end - 6, 6, "</svg>") == 0 && bytes.find("<svg") != std::string::npos;
}

}  // namespace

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

CurveTable read_curve_table(std::string_view text, const std::string& y_option) {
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
  const Axis y = ordinate(y_option);
  CurveTable table;
  table.y_column = y.column;
  table.y_label = y.label;
  const int c_curve = column("curve"), c_ay = column("ay"), c_y = column(y.column);
  for (const auto& [index, name] : {std::pair<int, std::string>{c_curve, "curve"}, {c_ay, "ay"}, {c_y, y.column}}) {
    if (index < 0) {
      bad_input("the CSV has no column \"" + printable_line(name) +
                "\"; plot reads the curves of `cornering sweep` or `paper`");
    }
  }
  const int c_point = column("point"), c_man = column("manoeuvre"), c_held = column("held"), c_tyre = column("tyre");
  const int c_vehicle = column("vehicle"), c_differential = column("differential");
  // Study columns: whatever follows `point`, but the model's labels.
  std::vector<int> c_study;
  if (c_point >= 0) {
    for (int i = c_point + 1; i < static_cast<int>(header.size()); ++i) {
      if (i != c_tyre && i != c_vehicle && i != c_differential) c_study.push_back(i);
    }
  }

  std::map<long long, std::size_t> index_of;  // curve id -> position in table.series
  std::vector<std::string> f;
  std::size_t row = 1;
  while (next_line(text, at, line)) {
    ++row;
    if (line.empty()) continue;
    if (!split_fields(line, f)) bad_input("CSV row " + std::to_string(row) + " has a quoted field that is not closed");
    if (f.size() != header.size()) {
      bad_input("CSV row " + std::to_string(row) + " has " + std::to_string(f.size()) + " fields, the header " +
                std::to_string(header.size()));
    }
    long long id = 0;
    double ay = 0, value = 0;
    if (!parse_curve_id(f[c_curve], id) || !parse_double(f[c_ay], ay)) {
      bad_input("CSV row " + std::to_string(row) + ": curve must be an integer and ay a number");
    }
    auto found = index_of.find(id);
    if (found == index_of.end()) {
      if (table.series.size() == PlotLimits::max_curves) {
        bad_input("the CSV holds more than " + std::to_string(PlotLimits::max_curves) +
                  " curves; one picture draws at most that many");
      }
      PlotSeries s;
      s.id = id;
      double held = 0;
      if (c_man >= 0 && c_held >= 0 && parse_double(f[c_held], held)) s.title = held_label(f[c_man], held);
      if (s.title.empty()) s.title = "curve " + std::to_string(id);
      for (int c : c_study) {
        s.title += ", " + header[c] + " = " + f[c];
        if (s.title.size() > PlotLimits::max_title_chars) break;
      }
      s.title = bounded_title(s.title);
      s.base = s.title;
      if (c_tyre >= 0) {
        s.tyre = f[c_tyre].substr(0, 64);
        s.dashed = s.tyre.rfind("linear", 0) == 0;
        s.title = bounded_title(s.title + " (" + s.tyre + ")");
      }
      found = index_of.emplace(id, table.series.size()).first;
      table.series.push_back(std::move(s));
    }
    PlotSeries& s = table.series[found->second];
    const bool fold = c_point >= 0 && f[c_point] == "fold";
    if (!parse_double(f[c_y], value) || !std::isfinite(value * y.scale)) {  // e.g. the understeer gradient at a fold
      if (fold && s.before_fold == 0) s.before_fold = s.points.size();
      continue;
    }
    s.points.emplace_back(ay, value * y.scale);
    const bool clutch_switch = c_point >= 0 && (f[c_point] == "stick" || f[c_point] == "slip");
    if (clutch_switch) table.switches.emplace_back(ay, value * y.scale);
    if (fold) {
      table.folds.emplace_back(ay, value * y.scale);
      if (s.before_fold == 0) s.before_fold = s.points.size();
    }
  }
  if (table.series.empty()) bad_input("the CSV holds no curve");
  // The tyre in the legend only where the curves' tyres differ (the paper's figures).
  bool one_tyre = true;
  for (const PlotSeries& s : table.series) one_tyre = one_tyre && s.tyre == table.series.front().tyre;
  if (one_tyre) {
    for (PlotSeries& s : table.series) s.title = s.base;
  }
  std::size_t numbers = 0;
  for (const PlotSeries& s : table.series) numbers += s.points.size();
  if (numbers == 0) bad_input("the column \"" + printable_line(y.column) + "\" holds no number to draw");
  return table;
}

void append_curve_table(CurveTable& into, CurveTable from, const std::string& label) {
  if (from.y_column != into.y_column) {
    throw PlotError(PlotError::Kind::bad_input, "the files draw different columns: " + printable_line(into.y_column) +
                                                    " and " + printable_line(from.y_column));
  }
  if (into.series.size() + from.series.size() > PlotLimits::max_curves) {
    throw PlotError(PlotError::Kind::bad_input, "the files hold more than " + std::to_string(PlotLimits::max_curves) +
                                                    " curves; one picture draws at most that many");
  }
  // The label is what tells the files apart: it is kept whole, and the
  // entry before it shortened if the two would be too long.
  const std::string suffix = label.empty() ? std::string() : ", " + bounded_to(label, PlotLimits::max_title_chars / 2);
  auto with_label = [&](const std::string& text) {
    return bounded_to(text, PlotLimits::max_title_chars - suffix.size()) + suffix;
  };
  for (PlotSeries& s : from.series) {
    s.title = with_label(s.title);
    s.base = with_label(s.base);
    into.series.push_back(std::move(s));
  }
  into.folds.insert(into.folds.end(), from.folds.begin(), from.folds.end());
  into.switches.insert(into.switches.end(), from.switches.begin(), from.switches.end());
}

std::string gnuplot_script(const CurveTable& table, const PlotOptions& options, bool png) {
  // The script holds numbers we formatted and strings through gnuplot_quote,
  // nothing else: no file name, no text from the CSV or the options outside
  // single quotes.
  std::ostringstream gp;
  gp << "set encoding utf8\n";
  gp << "set terminal " << (png ? "pngcairo" : "svg") << " size " << options.width << "," << options.height
     << " enhanced font 'sans,11' background rgb 'white'\n";
  gp << "set output\n";  // standard output: a memory file of ours
  // Legend entries say what tells the curves apart: a part every entry starts
  // with (the manoeuvre of a study, "u = 20 m/s, ") moves into the title.
  std::vector<std::string> entries;
  std::size_t longest = 0;
  for (const PlotSeries& s : table.series) entries.push_back(s.title);
  std::string shared;
  if (entries.size() > 1 && options.title.empty()) {  // a title given keeps the entries whole
    const std::size_t cut = entries[0].find(", ");
    const std::string head = cut == std::string::npos ? std::string() : entries[0].substr(0, cut + 2);
    const bool all = !head.empty() && std::all_of(entries.begin(), entries.end(), [&](const std::string& e) {
      return e.size() > head.size() && e.compare(0, head.size(), head) == 0;
    });
    if (all) {
      shared = head.substr(0, cut);
      for (std::string& e : entries) e.erase(0, head.size());
    }
  }
  for (const std::string& e : entries) longest = std::max(longest, e.size());
  std::string title = options.title;
  if (title.empty()) {
    if (table.y_column == "delta_minus_l_rho") {
      title = "Handling diagram";
    } else {  // the axis label without its enhanced-text markup (M_{z2} -> Mz2): the title is not enhanced
      for (std::size_t i = 0; i < table.y_label.size(); ++i) {
        const char c = table.y_label[i];
        if ((c == '_' || c == '^') && i + 1 < table.y_label.size() && table.y_label[i + 1] == '{') continue;
        if (c == '{' || c == '}') continue;
        title += c;
      }
    }
    if (!shared.empty()) title += ": " + shared;
  }
  gp << "set title " << gnuplot_quote(title) << " noenhanced\n";
  gp << "set xlabel " << gnuplot_quote(table.x_label) << "\n";
  // The label is enhanced text (M_{z2}) only when it is one of ours.
  const bool own_label = table.y_label.find("(SI units)") == std::string::npos;
  gp << "set ylabel " << gnuplot_quote(table.y_label) << (own_label ? "" : " noenhanced") << "\n";
  // Many or long entries go under the plot, so that the data keep the width.
  gp << "set grid\nset key " << (entries.size() > 6 || longest > 28 ? "below box" : "outside right top box") << "\n";
  // Frame the curves up to their folds: past a fold a curve runs far off (a
  // drift with counter-steer) and would squash the part people read.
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
  if (std::isfinite(lo) && std::isfinite(hi)) {
    const double pad = std::max(0.25 * (hi - lo), 1e-9 + 1e-6 * std::max(std::abs(lo), std::abs(hi)));
    gp << "set yrange [" << lo - pad << ":" << hi + pad << "]\n";
  }
  if (std::isfinite(xmin) && xmin >= 0.0 && xmax > 0.0) gp << "set xrange [0:" << 1.05 * xmax << "]\n";
  gp.precision(10);
  for (std::size_t i = 0; i < table.series.size(); ++i) {
    gp << "$c" << i << " << EOD\n";
    for (const auto& [x, v] : table.series[i].points) gp << x << " " << v << "\n";
    gp << "EOD\n";
  }
  if (!table.folds.empty()) {
    gp << "$folds << EOD\n";
    for (const auto& [x, v] : table.folds) gp << x << " " << v << "\n";
    gp << "EOD\n";
  }
  if (!table.switches.empty()) {
    gp << "$switches << EOD\n";
    for (const auto& [x, v] : table.switches) gp << x << " " << v << "\n";
    gp << "EOD\n";
  }
  // One colour per manoeuvre; linear tyres dashed, Magic Formula solid.
  std::vector<std::string> bases;
  gp << "plot ";
  for (std::size_t i = 0; i < table.series.size(); ++i) {
    const PlotSeries& s = table.series[i];
    auto it = std::find(bases.begin(), bases.end(), s.base);
    const std::size_t colour = static_cast<std::size_t>(it - bases.begin());
    if (it == bases.end()) bases.push_back(s.base);
    const bool dashed = s.dashed;
    gp << (i ? ", \\\n     " : "") << "$c" << i << " using 1:2 with lines lw 2 lc " << colour + 1 << " dt "
       << (dashed ? 2 : 1) << " title " << gnuplot_quote(entries[i]) << " noenhanced";
  }
  if (!table.folds.empty()) gp << ", \\\n     $folds using 1:2 with points pt 7 ps 1.3 lc rgb 'black' title 'fold'";
  if (!table.switches.empty()) {
    gp << ", \\\n     $switches using 1:2 with points pt 6 ps 1.6 lw 2 lc rgb 'black' title 'clutch sticks or slips'";
  }
  gp << "\nunset output\n";

  return gp.str();
}

void check_plot_output(const std::string& output) {
  const std::string ext = lower_extension(output);
  if (ext != ".png" && ext != ".svg") {
    throw PlotError(PlotError::Kind::bad_input, printable_line(output) + ": the picture must be a .png or .svg file");
  }
  try {
    check_output_path(output);
  } catch (const OutputError& e) {
    throw PlotError(PlotError::Kind::io, e.what());
  }
}

void plot_curves(const std::string& csv_text, const std::string& output, const PlotOptions& options) {
  check_plot_output(output);
  plot_table(read_curve_table(csv_text, options.y), output, options);
}

void plot_table(const CurveTable& table, const std::string& output, const PlotOptions& options) {
  check_plot_output(output);
  const std::string ext = lower_extension(output);
  if (options.width < 100 || options.height < 100 || options.width > 10000 || options.height > 10000) {
    throw PlotError(PlotError::Kind::bad_input, "the picture size must be between 100 and 10000");
  }
  if (table.series.empty()) throw PlotError(PlotError::Kind::bad_input, "nothing to draw");
  std::string picture, messages;
  const int status = run_gnuplot(gnuplot_script(table, options, ext == ".png"), options.cancel, picture, messages);
  messages = printable_line(messages.size() > 600 ? messages.substr(0, 600) + "..." : messages);
  if (status != 0) {
    throw PlotError(PlotError::Kind::gnuplot_failed, "gnuplot failed (exit " + std::to_string(status) + "): " + messages);
  }
  if (!complete_picture(picture, ext)) {
    throw PlotError(PlotError::Kind::gnuplot_failed, "gnuplot gave an incomplete picture (" +
                                                         std::to_string(picture.size()) + " bytes): " + messages);
  }
  try {
    write_output(output, picture);
  } catch (const OutputError& e) {
    throw PlotError(PlotError::Kind::io, e.what());
  }
}

}  // namespace cornering
