// hjb::levelset::Custom: the checks of a CompiledModel, its optimal control and disturbance at a
// point, and the dispatch of a solve to the instantiation of its dimension.
#include "hjtab/hjb/levelset/custom_model.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "custom_solve.hpp"
#include "custom_tables.hpp"
#include "hjtab/error.hpp"
#include "hjtab/hjb/levelset/spec.hpp"

namespace hjtab::hjb::levelset {
namespace {

[[noreturn]] void refuse(const std::string& field, const std::string& what) {
  throw Error(ErrorCode::kInvalidArgument, "levelset model 'custom': " + field + ": " + what);
}

void check_boxes(const std::vector<hjb::CustomBox>& boxes, const std::string& field) {
  for (std::size_t j = 0; j < boxes.size(); ++j) {
    const hjb::CustomBox& b = boxes[j];
    const std::string at = field + "[" + std::to_string(j) + "] '" + b.name + "'";
    if (!std::isfinite(b.lo) || !std::isfinite(b.hi))
      refuse(at, "bounds " + std::to_string(b.lo) + ", " + std::to_string(b.hi) +
                     ": expected finite numbers");
    if (!(b.lo <= b.hi))
      refuse(at, "lo " + std::to_string(b.lo) + " > hi " + std::to_string(b.hi) +
                     ": an empty box");
  }
}

constexpr std::size_t kMinDim = 2, kMaxDim = 6;

const hjb::CompiledModel& compiled(const Custom& c) {
  if (!c.model || !c.model->f) refuse("f", "no compiled dynamics");
  return *c.model;
}

// p . f(x, u, d)
double pf(const hjb::CompiledModel& m, std::span<const double> x, const double* u,
          const double* d, std::span<const double> p) {
  std::vector<double> dx(m.state_dim());
  m.dynamics(x.data(), u, d, dx.data());
  double s = 0;
  for (std::size_t k = 0; k < dx.size(); ++k) s += p[k] * dx[k];
  return s;
}

std::vector<double> centre(const std::vector<hjb::CustomBox>& b) {
  std::vector<double> c;
  for (const hjb::CustomBox& e : b) c.push_back(0.5 * (e.lo + e.hi));
  return c;
}

// The vertex per component optimising p . f: sgn(p . (f(c + r e_j) - f(c))) picks the end;
// `lower` selects the end that lowers p . f. Centre where the column is orthogonal to p.
std::vector<double> vertex(const std::vector<hjb::CustomBox>& box, bool lower,
                           const std::function<double(const std::vector<double>&)>& value) {
  std::vector<double> c = centre(box), out = c;
  const double f0 = value(c);
  for (std::size_t j = 0; j < box.size(); ++j) {
    std::vector<double> v = c;
    v[j] = box[j].hi;
    const double q = value(v) - f0;
    if (q != 0) out[j] = (q > 0) == lower ? box[j].lo : box[j].hi;
  }
  return out;
}

bool affine(const hjb::CompiledModel& m) {
  return m.info.affine_in_u && (m.disturbance_dim() == 0 || m.info.affine_in_d);
}

void check_point(const hjb::CompiledModel& m, std::span<const double> x,
                 std::span<const double> p) {
  if (x.size() != m.state_dim() || p.size() != m.state_dim())
    refuse("optimal control", "a point of " + std::to_string(x.size()) + " and a costate of " +
                                  std::to_string(p.size()) + " coordinates, the model has " +
                                  std::to_string(m.state_dim()) + " states");
}

// Sampled best response: the control minimising (reach) the max over disturbances, and the
// disturbance answering it.
std::pair<std::vector<double>, std::vector<double>> sampled_optimum(
    const Custom& c, std::span<const double> x, std::span<const double> p) {
  const hjb::CompiledModel& m = *c.model;
  const bool minimise = c.mode == ControlMode::kMin;
  const std::size_t n = std::max<std::size_t>(2, c.options.samples_per_axis);
  std::size_t su = 1, sd = 1;
  const std::vector<double> us = detail::custom_box_samples(m.info.controls, n, su);
  const std::vector<double> ds = detail::custom_box_samples(m.info.disturbances, n, sd);
  const std::size_t nu = m.control_dim(), nd = m.disturbance_dim();
  double best = minimise ? std::numeric_limits<double>::infinity()
                         : -std::numeric_limits<double>::infinity();
  std::size_t bu = 0, bd = 0;
  for (std::size_t s = 0; s < su; ++s) {
    double inner = -best;
    std::size_t id = 0;
    for (std::size_t q = 0; q < sd; ++q) {
      const double v = pf(m, x, us.data() + s * nu, nd ? ds.data() + q * nd : nullptr, p);
      if (minimise ? v > inner : v < inner) inner = v, id = q;
    }
    if (minimise ? inner < best : inner > best) best = inner, bu = s, bd = id;
  }
  return {std::vector<double>(us.begin() + bu * nu, us.begin() + (bu + 1) * nu),
          nd ? std::vector<double>(ds.begin() + bd * nd, ds.begin() + (bd + 1) * nd)
             : std::vector<double>{}};
}

}  // namespace

Custom make_custom(hjb::CompiledModel model, ControlMode mode,
                   const CustomLevelSetOptions& options) {
  const hjb::CustomModelInfo& i = model.info;
  if (!model.f) refuse("f", "no compiled dynamics");
  const std::size_t D = i.states.size();
  if (D < kMinDim || D > kMaxDim)
    refuse("states", std::to_string(D) + " states; the level-set solver takes " +
                         std::to_string(kMinDim) + " to " + std::to_string(kMaxDim));
  if (i.controls.empty()) refuse("controls", "none; expected at least one");
  check_boxes(i.controls, "controls");
  check_boxes(i.disturbances, "disturbances");
  if (!i.translation.empty() && i.translation.size() != D)
    refuse("translation", std::to_string(i.translation.size()) + " flags for " +
                              std::to_string(D) + " states");
  if (i.parameter_values.size() != i.parameter_names.size())
    refuse("parameters", std::to_string(i.parameter_values.size()) + " values for " +
                             std::to_string(i.parameter_names.size()) + " names");
  if (options.samples_per_axis < 2)
    refuse("samples_per_axis", std::to_string(options.samples_per_axis) + ": expected >= 2");
  Custom c;
  c.model = std::make_shared<const hjb::CompiledModel>(std::move(model));
  c.mode = mode;
  c.options = options;
  return c;
}

void check_custom_grid(const Custom& model, const Grid& grid) {
  detail::check_custom_tables_grid(compiled(model), grid);
}

void Custom::dynamics(std::span<const double> x, std::span<const double> u,
                      std::span<const double> d, std::span<double> dx) const {
  const hjb::CompiledModel& m = compiled(*this);
  if (x.size() != m.state_dim() || u.size() != m.control_dim() ||
      d.size() != m.disturbance_dim() || dx.size() != m.state_dim())
    refuse("dynamics", "sizes x " + std::to_string(x.size()) + ", u " + std::to_string(u.size()) +
                           ", d " + std::to_string(d.size()) + ", expected " +
                           std::to_string(m.state_dim()) + ", " + std::to_string(m.control_dim()) +
                           ", " + std::to_string(m.disturbance_dim()));
  m.dynamics(x.data(), u.data(), d.empty() ? nullptr : d.data(), dx.data());
}

std::vector<double> Custom::optimal_control(std::span<const double> x,
                                            std::span<const double> p) const {
  const hjb::CompiledModel& m = compiled(*this);
  check_point(m, x, p);
  if (!affine(m)) return sampled_optimum(*this, x, p).first;
  const std::vector<double> d = centre(m.info.disturbances);
  const double* dp = d.empty() ? nullptr : d.data();
  return vertex(m.info.controls, mode == ControlMode::kMin,
                [&](const std::vector<double>& u) { return pf(m, x, u.data(), dp, p); });
}

std::vector<double> Custom::optimal_disturbance(std::span<const double> x,
                                                std::span<const double> p) const {
  const hjb::CompiledModel& m = compiled(*this);
  check_point(m, x, p);
  if (m.disturbance_dim() == 0) return {};
  if (!affine(m)) return sampled_optimum(*this, x, p).second;
  const std::vector<double> u = centre(m.info.controls);
  return vertex(m.info.disturbances, mode == ControlMode::kMax,
                [&](const std::vector<double>& d) { return pf(m, x, u.data(), d.data(), p); });
}

std::vector<std::string> Custom::control_names() const {
  std::vector<std::string> out;
  for (const hjb::CustomBox& b : compiled(*this).info.controls) out.push_back(b.name);
  return out;
}

std::vector<std::string> Custom::disturbance_names() const {
  std::vector<std::string> out;
  for (const hjb::CustomBox& b : compiled(*this).info.disturbances) out.push_back(b.name);
  return out;
}

namespace {

template <class F>
LevelSetResult by_dimension(std::size_t D, F&& f) {
  switch (D) {
    case 2: return f(std::integral_constant<std::size_t, 2>{});
    case 3: return f(std::integral_constant<std::size_t, 3>{});
    case 4: return f(std::integral_constant<std::size_t, 4>{});
    case 5: return f(std::integral_constant<std::size_t, 5>{});
    case 6: return f(std::integral_constant<std::size_t, 6>{});
    default:
      refuse("states", std::to_string(D) + " states; the level-set solver takes " +
                           std::to_string(kMinDim) + " to " + std::to_string(kMaxDim));
  }
}

}  // namespace

LevelSetResult solve_levelset(const Custom& model, const LevelSetProblem& prob,
                              const LevelSetOptions& opt) {
  opt.validate();
  prob.validate();
  auto tables = std::make_shared<const detail::CustomTables>(
      detail::build_custom_tables(model, prob.grid));
  return by_dimension(model.dim(), [&](auto d) {
#ifndef HJTAB_NO_CUSTOM_SOLVERS  // the fuzz build reads custom models but solves none
    return detail::solve_custom<decltype(d)::value>(tables, prob, opt);
#else
    return refuse("model", "this build solves no custom models (HJTAB_NO_CUSTOM_SOLVERS)"), LevelSetResult{};
#endif
  });
}

LevelSetResult solve_levelset_slab(const Custom& model, const LevelSetProblem& prob,
                                   const LevelSetOptions& opt, hjb::SlabComm& comm,
                                   hjb::SlabLayout* layout_out) {
  opt.validate();
  prob.validate();
  auto tables = std::make_shared<const detail::CustomTables>(
      detail::build_custom_tables(model, prob.grid));
  return by_dimension(model.dim(), [&](auto d) {
#ifndef HJTAB_NO_CUSTOM_SOLVERS  // the fuzz build reads custom models but solves none
    return detail::solve_custom_slab<decltype(d)::value>(tables, prob, opt, comm, layout_out);
#else
    return refuse("model", "this build solves no custom models (HJTAB_NO_CUSTOM_SOLVERS)"), LevelSetResult{};
#endif
  });
}

AnyModel make_custom_levelset_model(hjb::CompiledModel model, ControlMode mode,
                                    const CustomLevelSetOptions& options) {
  return make_custom(std::move(model), mode, options);
}

}  // namespace hjtab::hjb::levelset
