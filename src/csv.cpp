#include "cornering/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>

namespace cornering {

namespace {

constexpr std::string_view kStateColumns[] = {
    "manoeuvre", "held", "ay",   "u",    "beta", "rho",  "delta", "delta_minus_l_rho",
    "alpha1",    "alpha2", "xi21", "xi22", "Mz2",  "Fx21", "Fx22",  "Fy1",
    "Fy2",       "Fz11", "Fz12", "Fz21", "Fz22", "stable"};
static_assert(std::size(kStateColumns) == kSteadyStateNumbers + 2,
              "manoeuvre, one column per value of steady_state_values(), stable");

}  // namespace

const std::vector<std::string_view>& steady_state_columns() {
  static const std::vector<std::string_view> columns(std::begin(kStateColumns), std::end(kStateColumns));
  return columns;
}

std::array<double, kSteadyStateNumbers> steady_state_values(const SteadyState& s, double wheelbase) {
  return {s.manoeuvre.held, s.ay,   s.u,    s.beta, s.rho,  s.delta, s.delta_minus_l_rho(wheelbase),
          s.alpha1,         s.alpha2, s.xi21, s.xi22, s.Mz2,  s.Fx21,  s.Fx22,
          s.Fy1,            s.Fy2,  s.Fz11, s.Fz12, s.Fz21, s.Fz22};
}

std::vector<std::string_view> curve_columns() {
  std::vector<std::string_view> c = {"curve"};
  const auto& s = steady_state_columns();
  c.insert(c.end(), s.begin(), s.end());
  c.push_back("understeer_gradient");
  c.push_back("point");
  return c;
}

std::string format_double(double x) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

CsvWriter::CsvWriter(std::vector<std::string> extra_columns) : extra_columns_(std::move(extra_columns)) {}

void CsvWriter::header(const std::vector<std::string_view>& columns) {
  bool first = true;
  for (std::string_view c : columns) {
    if (!first) text_ += ',';
    text_ += c;
    first = false;
  }
  for (const std::string& c : extra_columns_) {
    text_ += ',';
    text_ += c;
  }
  text_ += '\n';
}

void CsvWriter::solve_header() { header(steady_state_columns()); }
void CsvWriter::curve_header() { header(curve_columns()); }

void CsvWriter::number(double x) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  text_.append(buffer, r.ptr);
}

void CsvWriter::field(std::string_view s) { text_ += s; }

bool CsvWriter::state_fields(const SteadyState& s, double wheelbase) {
  const std::array<double, kSteadyStateNumbers> values = steady_state_values(s, wheelbase);
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  // The fields go into one stack buffer and the string grows once per row:
  // appending field by field made small copies the largest cost of a study.
  char row[32 * 24];
  char* at = row;
  const std::string_view kind = to_string(s.manoeuvre.kind);
  at = std::copy(kind.begin(), kind.end(), at);
  for (double v : values) {
    *at++ = ',';
    at = std::to_chars(at, row + sizeof row, v).ptr;
  }
  *at++ = ',';
  *at++ = s.stable ? '1' : '0';
  text_.append(row, at);
  return true;
}

bool CsvWriter::extra_fields(const std::vector<std::string>& extra) {
  if (extra.size() != extra_columns_.size()) return false;
  for (const std::string& v : extra) {
    if (v.find_first_of(",\n\r\"") != std::string::npos) return false;
  }
  for (const std::string& v : extra) {
    text_ += ',';
    text_ += v;
  }
  return true;
}

bool CsvWriter::solve_row(const SteadyState& s, double wheelbase, const std::vector<std::string>& extra) {
  const std::size_t mark = text_.size();
  if (!state_fields(s, wheelbase) || !extra_fields(extra)) {
    text_.resize(mark);
    return false;
  }
  text_ += '\n';
  return true;
}

bool CsvWriter::curve_row(int curve, const CurvePoint& p, double wheelbase, const std::vector<std::string>& extra) {
  const std::size_t mark = text_.size();
  text_ += std::to_string(curve);
  text_ += ',';
  if (!state_fields(p.state, wheelbase)) {
    text_.resize(mark);
    return false;
  }
  text_ += ',';
  if (p.understeer_gradient && std::isfinite(*p.understeer_gradient)) number(*p.understeer_gradient);
  text_ += ',';
  field(to_string(p.kind));
  if (!extra_fields(extra)) {
    text_.resize(mark);
    return false;
  }
  text_ += '\n';
  return true;
}

}  // namespace cornering
