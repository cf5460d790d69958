// A spec-written model (hjb::CompiledModel, f(x, u, d) compiled to native code) flown by the
// level-set solver: H(x, p) = min_u max_d p . f (reach) or max_u min_d (avoid) from tables of f
// precomputed at the grid's nodes, so the hot loop never calls through the function pointer.
#pragma once
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hjtab/hjb/custom/compiled_model.hpp"
#include "hjtab/hjb/levelset/models.hpp"
#include "hjtab/hjb/levelset/problem.hpp"

namespace hjtab::hjb {
class SlabComm;
struct SlabLayout;
}  // namespace hjtab::hjb

namespace hjtab::hjb::levelset {

// How the costate enters the Lax-Friedrichs bound of an affine model. kState: alpha_k(x) =
// |a_k| + sum_j |B_kj| r_j + sum_l |E_kl| r_l, the exact bound of |f_k| over the boxes (ToolboxLS's
// air3D, hj_reachability's affine dynamics). kCostate: the bound over the costate box as well
// (ToolboxLS partialFunc with derivMin/Max, the built-in unicycle): a column whose p . B_j keeps
// one sign on the box fixes its vertex. kAuto: kCostate where that can change the bound (some f_k
// is a sum of two terms of which one is a column), else kState.
enum class CustomAlpha { kAuto, kState, kCostate };

struct CustomLevelSetOptions {
  CustomAlpha alpha = CustomAlpha::kState;
  // Non-affine (or u-d bilinear) dynamics: sample points per control / disturbance component,
  // equally spaced with both ends, optimised over their product.
  std::size_t samples_per_axis = 5;
  // Tables of f at the samples are precomputed per node while they fit this many bytes; beyond
  // it the Hamiltonian calls f at every sample (slow: samples x nodes calls per stage).
  std::size_t table_memory_bytes = std::size_t(512) << 20;
};

// The model: D = the CompiledModel's state count (2..6), the grid's axes in the states' order.
struct Custom {
  static constexpr std::string_view kName = "custom";
  std::shared_ptr<const hjb::CompiledModel> model;
  ControlMode mode = ControlMode::kMin;
  CustomLevelSetOptions options;

  std::size_t dim() const { return model ? model->state_dim() : 0; }
  // f(x, u, d) at any state (d empty when the model has none); throws on a wrong size.
  void dynamics(std::span<const double> x, std::span<const double> u, std::span<const double> d,
                std::span<double> dx) const;
  // The optimising control / disturbance at x for costate p: box vertices per component for an
  // affine model (centre where p . B_j = 0), the best sample otherwise.
  std::vector<double> optimal_control(std::span<const double> x, std::span<const double> p) const;
  std::vector<double> optimal_disturbance(std::span<const double> x,
                                          std::span<const double> p) const;
  std::vector<std::string> control_names() const;
  std::vector<std::string> disturbance_names() const;
};

// Checks the CompiledModel (dimension 2..6, boxes, sizes; hjtab::Error naming the field) and wraps it.
Custom make_custom(hjb::CompiledModel model, ControlMode mode,
                   const CustomLevelSetOptions& options = {});

// The grid must be the model's states in order (count, and names where both have them).
void check_custom_grid(const Custom& model, const Grid& grid);

// The level-set solves of a Custom: non-templates, chosen over solve_levelset<Model> and
// solve_levelset_slab<Model>; each dimension is compiled in its own file (custom_solve_<D>.cpp).
LevelSetResult solve_levelset(const Custom& model, const LevelSetProblem& prob,
                              const LevelSetOptions& opt);
LevelSetResult solve_levelset_slab(const Custom& model, const LevelSetProblem& prob,
                                   const LevelSetOptions& opt, hjb::SlabComm& comm,
                                   hjb::SlabLayout* layout_out = nullptr);

}  // namespace hjtab::hjb::levelset
