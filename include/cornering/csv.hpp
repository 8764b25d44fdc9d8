// CSV output: one header line, one row per steady state, SI units and radians,
// numbers in their shortest exact (round-trip) decimal form. No comment lines:
// pandas, gnuplot and spreadsheets read the files directly.
#pragma once

#include "cornering/continuation.hpp"
#include "cornering/steady_state_result.hpp"

#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cornering {

/// The columns of `cornering solve`, in order: "manoeuvre", the
/// kSteadyStateNumbers numeric columns, "stable".
const std::vector<std::string_view>& steady_state_columns();
constexpr std::size_t kSteadyStateNumbers = 20;
/// The numeric columns' values of a state, in the order of
/// steady_state_columns() (held, ay, u, ... Fz22), SI units and radians.
std::array<double, kSteadyStateNumbers> steady_state_values(const SteadyState& s, double wheelbase);
/// The columns of `cornering sweep`: curve, the steady-state columns,
/// understeer_gradient, point.
std::vector<std::string_view> curve_columns();

/// Shortest decimal text that reads back to exactly x ("inf"/"nan" are never
/// produced by the writers: they refuse non-finite values).
std::string format_double(double x);

/// Builds CSV text row by row into one reusable buffer.
class CsvWriter {
 public:
  /// Extra trailing columns (the varied keys of a parameter study, ...);
  /// their fields are given per row as text.
  explicit CsvWriter(std::vector<std::string> extra_columns = {});

  void solve_header();
  void curve_header();
  /// A steady-state row; false (and nothing written) if a value is not finite.
  bool solve_row(const SteadyState& s, double wheelbase, const std::vector<std::string>& extra = {});
  /// A curve row; the understeer gradient is written empty at a fold.
  bool curve_row(int curve, const CurvePoint& p, double wheelbase, const std::vector<std::string>& extra = {});

  const std::string& text() const { return text_; }
  /// Moves out the text written so far, to stream it; the next rows continue
  /// the same table.
  std::string take() { return std::exchange(text_, std::string()); }
  /// Continues in `buffer`'s storage, dropping its content and the text
  /// written so far: a buffer returned after take() is reused, not regrown.
  void reuse(std::string buffer) {
    text_ = std::move(buffer);
    text_.clear();
  }

 private:
  void header(const std::vector<std::string_view>& columns);
  void number(double x);
  void field(std::string_view s);
  bool state_fields(const SteadyState& s, double wheelbase);
  bool extra_fields(const std::vector<std::string>& extra);

  std::vector<std::string> extra_columns_;
  std::string text_;
};

}  // namespace cornering
