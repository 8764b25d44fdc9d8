// The yaw moment diagram (see ymd.hpp): the grid's checks, the builder's
// dispatch to the lines of the model's differential (ymd_lines.hpp, compiled
// per policy), and the diagram's numbers.
#include "cornering/ymd/ymd.hpp"
#include "cornering/error.hpp"

#include "steady_state/solver_detail.hpp"
#include "ymd/ymd_lines.hpp"

#include <algorithm>
#include <cmath>

namespace cornering {

std::string_view to_string(YmdStatus s) {
  switch (s) {
    case YmdStatus::solved: return "solved";
    case YmdStatus::beyond_fold: return "beyond-fold";
    case YmdStatus::physical_limit: return "physical-limit";
    case YmdStatus::outside_range: return "outside-range";
    case YmdStatus::not_converged: return "not-converged";
    case YmdStatus::interrupted: return "interrupted";
  }
  return "?";
}

std::string_view to_string(YmdPointKind k) {
  switch (k) {
    case YmdPointKind::node: return "node";
    case YmdPointKind::trim: return "trim";
  }
  return "?";
}

std::string YmdGrid::invalid_reason(const ModelRange& range) const {
  using detail::format_number;
  if (!std::isfinite(speed) || !(speed > 0.0)) return "the speed must be a number > 0 m/s";
  if (speed > range.max_speed) {
    return "the speed must be within the model's range, u <= " + format_number(range.max_speed) + " m/s";
  }
  if (beta.empty()) return "no sideslip angles";
  if (delta.empty()) return "no steer angles";
  auto check = [](const std::vector<double>& v, double bound, const char* name) -> std::string {
    for (double x : v) {
      if (!std::isfinite(x)) return "every angle must be a finite number";
      if (std::abs(x) > bound) {
        return std::string("every ") + name + " must be within the model's range, |" + name +
               "| <= " + format_number(bound) + " rad";
      }
    }
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      return std::string("a value of ") + name + " is given twice";
    }
    return "";
  };
  if (std::string why = check(beta, range.max_abs_beta, "beta"); !why.empty()) return why;
  return check(delta, range.max_abs_delta, "delta");
}

std::string YmdOptions::invalid_reason() const {
  if (!(max_step > 0.0 && max_step <= 0.5)) return "max_step must be in (0, 0.5]";
  if (max_steps < 2 || max_steps > 10'000'000) return "max_steps must be in [2, 1e7]";
  if (!(max_turn_deg > 0.0 && max_turn_deg < 90.0)) return "max_turn_deg must be in (0, 90)";
  if (!(solver.residual_tolerance > 0.0 && solver.residual_tolerance < 1e-3)) {
    return "solver.residual_tolerance must be in (0, 1e-3)";
  }
  return "";
}

struct YmdBuilder::Impl {
  Impl(Model m, const YmdOptions& o) : model(std::move(m)), options(o) {
    const std::string why = options.invalid_reason();
    if (!why.empty()) throw OptionsError("YmdOptions: " + why);
    // The diagram holds ax = 0; the quasi-steady model (for the full pitch
    // balance) adds the front wheels' slips and the torque demand to the
    // balanced unknowns, and its drive and brake regimes.
    lines = detail::make_model_policy<detail::YmdLines>(model, model, options);
  }
  Model model;
  YmdOptions options;
  detail::PerModelPolicy<detail::YmdLines> lines;
};

YmdBuilder::YmdBuilder(Model model, const YmdOptions& options)
    : impl_(std::make_unique<Impl>(std::move(model), options)) {}
YmdBuilder::~YmdBuilder() = default;
YmdBuilder::YmdBuilder(YmdBuilder&&) noexcept = default;
YmdBuilder& YmdBuilder::operator=(YmdBuilder&&) noexcept = default;

const Model& YmdBuilder::model() const { return impl_->model; }
const YmdOptions& YmdBuilder::options() const { return impl_->options; }

namespace {
void check_grid(const Model& model, const YmdGrid& grid) {
  const std::string why = grid.invalid_reason(model.range());
  if (!why.empty()) throw OptionsError("YmdGrid: " + why);
}
}  // namespace

void YmdBuilder::line(const YmdGrid& grid, std::size_t j, std::vector<YmdPoint>& nodes, std::vector<YmdPoint>& trim) {
  check_grid(impl_->model, grid);
  if (j >= grid.delta.size()) throw OptionsError("YmdBuilder::line: no steer angle " + std::to_string(j));
  std::visit([&](auto& lines) { lines->line(grid, j, nodes, trim); }, impl_->lines);
}

YmdPoint YmdBuilder::straight(const YmdGrid& grid) {
  check_grid(impl_->model, grid);
  return std::visit([&](auto& lines) { return lines->straight(grid); }, impl_->lines);
}

YawMomentDiagram YmdBuilder::build(const YmdGrid& grid) {
  check_grid(impl_->model, grid);
  YawMomentDiagram d;
  d.grid = grid;
  d.nodes.reserve(grid.nodes());
  std::vector<YmdPoint> nodes, trim;
  for (std::size_t j = 0; j < grid.delta.size(); ++j) {
    line(grid, j, nodes, trim);
    d.nodes.insert(d.nodes.end(), nodes.begin(), nodes.end());
    d.trim.insert(d.trim.end(), trim.begin(), trim.end());
  }
  d.straight = straight(grid);
  return d;
}

YawMomentDiagram make_ymd(const Model& model, const YmdGrid& grid, const YmdOptions& options) {
  YmdBuilder builder(model, options);
  return builder.build(grid);
}

namespace {
/// |ay| beyond the best so far (NaN: none yet); of two equal, the left turn (ay > 0).
bool larger(double ay, double best) {
  return !std::isfinite(best) || std::abs(ay) > std::abs(best) || (std::abs(ay) == std::abs(best) && ay > best);
}
}  // namespace

YmdMetrics ymd_metrics(const YawMomentDiagram& d) {
  YmdMetrics m;
  m.speed = d.grid.speed;
  for (const YmdPoint& p : d.nodes) {
    if (p.kind != YmdPointKind::node) continue;
    if (p.status != YmdStatus::solved) {
      if (p.status != YmdStatus::interrupted) ++m.empty;
      continue;
    }
    ++m.solved;
    if (larger(p.state.ay, m.limit_ay)) {
      m.limit_ay = p.state.ay;
      m.limit_Cn = p.Cn;
      m.limit_beta = p.beta;
      m.limit_delta = p.delta;
    }
  }
  for (const YmdPoint& p : d.trim) {
    if (p.status != YmdStatus::solved) continue;
    if (larger(p.state.ay, m.trim_ay_max)) {
      m.trim_ay_max = p.state.ay;
      m.trim_delta = p.delta;
      m.trim_beta = p.beta;
      m.trim_dN_dbeta = p.dN_dbeta;
      m.trim_dN_ddelta = p.dN_ddelta;
    }
  }
  if (d.straight.status == YmdStatus::solved) {
    m.straight_dN_dbeta = d.straight.dN_dbeta;
    m.straight_dN_ddelta = d.straight.dN_ddelta;
  }
  return m;
}

}  // namespace cornering
