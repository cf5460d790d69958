// The semi-Lagrangian solver behind a spec, before solving: validation of the spec's tables and
// the memory estimate of a situation's solve (the solve itself: sl_solve.cpp).
#include <sstream>

#include "sl_settings.hpp"

namespace hjtab::hjb::detail {
using sl::parse;
using sl::read_settings;
using sl::Settings;
using sl::with_model;

void validate_semi_lagrangian(const std::string& text, const std::string& source) {
  const toml::table root = parse(text, source);
  with_model(root, source, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    std::size_t nd = 0;
    const toml::array* grid_axes = nullptr;
    if (const toml::node* g = root.get("grid"))
      if (const toml::node* a = g->as_table() ? g->as_table()->get("axes") : nullptr)
        grid_axes = a->as_array(), nd = grid_axes ? grid_axes->size() : 0;
    // The axes' box as the spec gives it (plan_build has checked it), so that the target is
    // checked against it before any situation is solved; 2 nodes stand for any n.
    std::vector<Axis> axes(nd);
    for (std::size_t k = 0; k < nd; ++k) {
      axes[k] = Axis{std::to_string(k).insert(0, 1, 'a'), 0, 1, 2, false, ""};  // GCC 12 -Wrestrict on "a" + s
      const toml::table* t = grid_axes->get(k)->as_table();
      const auto bound = [t](const char* key) {
        const toml::node* n = t ? t->get(key) : nullptr;
        return n ? n->value<double>() : std::nullopt;
      };
      const double lo = bound("lo").value_or(NAN), hi = bound("hi").value_or(NAN);
      if (hi > lo && std::isfinite(hi - lo)) {  // false for a missing (NaN) bound
        axes[k].lo = lo, axes[k].hi = hi;
        axes[k].periodic = t->get("periodic") && t->get("periodic")->value<bool>().value_or(false);
      }
    }
    read_settings<M>(root, source, nd ? Grid(axes) : Grid(), model);
  });
}

// The solver's arrays (semi_lagrangian.hpp): per node the values and the next sweep's, the
// coordinates, the node flags, costs, discounts and terminal values, the foot table's layer index
// and, for policy iteration, the policies and the sparse system's triplets (2^D + 1 a row); per
// control its sample and costs; the foot table itself at most 64 MB. Computed in double, so a
// product of sizes cannot wrap.
MemoryEstimate memory_semi_lagrangian(const std::string& text, const std::string& source,
                                      const Grid& grid) {
  const toml::table root = parse(text, source);
  MemoryEstimate m;
  with_model(root, source, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    const Settings s = read_settings<M>(root, source, grid, model);
    constexpr double d = static_cast<double>(M::kStateDim);
    constexpr double corners = static_cast<double>(std::size_t{1} << M::kStateDim);
    double per_node = 16 + 8 * d + 1 + 24 + 4;
    if (s.problem.kind != ProblemKind::kFiniteHorizon &&
        s.options.scheme == Scheme::kPolicyIteration)
      per_node += 8 + 16 * (corners + 1) + 8;
    if (s.options.order == 2) per_node += 16;  // the target extension and per-node penalty
    double controls = 1;
    for (std::size_t k = 0; k < M::kControlDim; ++k)
      controls *= s.options.control_samples.empty()
                      ? 5.0
                      : static_cast<double>(s.options.control_samples[k]);
    const double per_control = 8.0 * static_cast<double>(M::kControlDim) + 3 * 8.0 + 24.0;
    const double nodes = static_cast<double>(grid.size());
    m.bytes = nodes * per_node + controls * per_control + 64e6;
    std::ostringstream o;
    o << "grid " << nodes << " nodes x " << per_node << " B + " << controls << " controls x "
      << per_control << " B + 64 MB of precomputed feet";
    m.detail = o.str();
  });
  return m;
}

}  // namespace hjtab::hjb::detail
