// What the level-set kernels of a Custom model read: f evaluated once per node of the grid's
// non-translation axes ("layers"), in double; the kernels convert to their precision.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include "hjtab/hjb/levelset/custom_model.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb::levelset::detail {

struct CustomTables {
  // kAffine: f = a(x) + B(x) u + E(x) d over boxes, optimum per component at a vertex (exact).
  // kSampled: the product of samples_per_axis points per component; f at the samples stored per
  // layer (values non-empty) or called in the Hamiltonian (values empty: over the memory bound).
  enum class Kind { kAffine, kSampled };
  Kind kind = Kind::kAffine;
  bool costate = false;  // affine: the kernel with alpha_range
  std::size_t dim = 0, nu = 0, nd = 0;
  double sign = -1.0;  // -1: the control minimises (reach), +1: it maximises (avoid)
  // Layer of node idx: sum_k idx[k] * layer_stride[k] (0 on translation axes).
  std::vector<std::size_t> layer_stride;
  std::size_t layers = 0;
  // Entries per layer: affine a, then r_j B_j (control j), then r_l E_l (disturbance l), each
  // dim long; sampled: f at sample (s, t), s < u_count outer, t < d_count inner, each dim long.
  std::size_t width = 0;
  // Sampled: the records, layer by layer. Affine: every entry e over the axes it varies along
  // only, at values[entry_offset[e] + sum_k idx[k] * entry_stride[e * dim + k]].
  std::shared_ptr<const std::vector<double>> values;
  std::vector<std::size_t> entry_offset, entry_stride;
  // Sampled only: per layer the bound max over samples of |f_k| (dim each), the samples
  // (u_count x nu, d_count x nd), and what calling f needs.
  std::shared_ptr<const std::vector<double>> alpha;
  std::vector<double> u_samples, d_samples;
  std::size_t u_count = 1, d_count = 1;
  std::shared_ptr<const hjb::CompiledModel> model;
  std::vector<std::vector<double>> coords;  // per axis, the grid's node coordinates
  std::string why_sampled;                  // for messages: why not the affine kernel
};

// The grid is the model's states in order: the count, and the names where both have them.
void check_custom_tables_grid(const hjb::CompiledModel& model, const Grid& grid);

// Samples of a box: n equally spaced points per component with both ends (one point where
// lo = hi), their product in row-major order; count gets the number of points.
std::vector<double> custom_box_samples(const std::vector<hjb::CustomBox>& box, std::size_t n,
                                       std::size_t& count);

// Evaluates f over the grid (refusing NaN/Inf with the node named, a grid that is not the
// model's states, translation axes on which f does vary) and picks the kernel.
CustomTables build_custom_tables(const Custom& model, const Grid& grid);

}  // namespace hjtab::hjb::levelset::detail
