// Test helpers: running the CLI, temporary folders, relative comparisons.
#pragma once

#include <cornering/cornering.hpp>
#include <cornering/internal/drivetrain/differentials.hpp>
#include <cornering/internal/steady_state/linear_estimate.hpp>
#include <cornering/internal/dynamics/stability.hpp>
#include <cornering/internal/steady_state/steady_state_report.hpp>
#include <cornering/internal/steady_state/system.hpp>
#include <cornering/internal/tyres/tyre_isotropic_magic_formula.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

// The tests reach the internal equations (SteadyStateSystem, Kinematics, the
// tyre models) as if they were public: test code only.
namespace cornering {
using namespace detail;
}

namespace test {

/// |a - b| <= tol * max(|a|, |b|, floor)
inline bool close(double a, double b, double tol, double floor = 0.0) {
  return std::abs(a - b) <= tol * std::max({std::abs(a), std::abs(b), floor});
}

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

/// A fresh folder under the system temporary directory, removed at scope end.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "cornering-test-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs the cornering binary with `args` (already split), capturing output.
inline CliResult run_cli(const std::vector<std::string>& args) {
  static int counter = 0;
  TempDir dir;
  const std::string out = dir.file("stdout" + std::to_string(counter));
  const std::string err = dir.file("stderr" + std::to_string(counter++));
  std::string command = shell_quote(CORNERING_CLI);
  for (const std::string& a : args) command += " " + shell_quote(a);
  command += " > " + shell_quote(out) + " 2> " + shell_quote(err) + " < /dev/null";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

/// A parsed CSV: header names and rows of fields.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    FAIL("no column " << name);
    return -1;
  }
  double number(std::size_t row, const std::string& name) const {
    return std::stod(rows.at(row).at(column(name)));
  }
};

inline std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) fields.push_back(field);
  if (!line.empty() && line.back() == sep) fields.emplace_back();
  return fields;
}

inline Csv parse_csv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (first) {
      csv.header = split(line);
      first = false;
    } else {
      csv.rows.push_back(split(line));
    }
  }
  return csv;
}

/// max |F| of the scaled steady-state equations at a reported state, found
/// again from the state alone: an answer must be a solution.
/// The regime of the differential policy a reported state is in: a
/// limited-slip differential's clutch stuck (0) or slipping the way the law
/// says (1: Td - c dw > 0, 2: < 0); 0 for the others.
inline int regime_of(const cornering::Model& model, const cornering::SteadyState& s) {
  if (s.clutch != cornering::ClutchState::slipping) return 0;
  const cornering::Vehicle& v = model.vehicle();
  const double dw = s.u * (s.xi22 - s.xi21) / v.rear_axle.rolling_radius;
  return s.Td - v.limited_slip.viscous_coefficient * dw >= 0.0 ? 1 : 2;
}

/// The largest scaled residual of the steady-state equations at s (in its
/// regime). Compiled once, in support.cpp: the equations' instantiation for
/// every differential is heavy, and most test files ask for it.
double residual_norm(const cornering::Model& model, const cornering::SteadyState& s);
/// Every scaled residual at s from scratch, in the order of the equations
/// (row 2 is the yaw balance, eq. (2)); empty if s cannot be evaluated.
std::vector<double> residuals(const cornering::Model& model, const cornering::SteadyState& s);
/// The same for a quasi-steady state (docs/model.md section 15) in the drive
/// or, with `braking`, the braking regime (its unknowns from the state's ax,
/// front slips, T and Tb); empty if s cannot be evaluated.
std::vector<double> quasi_residuals(const cornering::Model& model, const cornering::SteadyState& s, bool braking);

inline std::string data_file(const std::string& relative) { return std::string(CORNERING_DATA_DIR) + "/" + relative; }

}  // namespace test
