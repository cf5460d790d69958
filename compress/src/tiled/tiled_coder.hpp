// The TILED coder's shared parts: one node's quantisation, a whole tile's stream, and the model
// prior, used by the plain layout (tiled.cpp) and the layered one (tiled_layered.cpp).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "blocks.hpp"
#include "range_encoder.hpp"

namespace hjtab::compress::detail {

inline constexpr double kEscapeBound = 1125899906842624.0;  // 2^50: larger residuals go verbatim

// Decisions per model probability (counting pass of the prior): [probability][bit].
using Counts = std::vector<std::array<std::uint32_t, 2>>;

// A stream's model at its start: the prior, or even odds without one; with counts, re counts
// every decision against it (training a prior).
inline void start_model(RangeEncoder& re, ResidualModel& model, const ResidualModel* prior,
                        Counts* counts) {
  model.reset();
  if (prior) model = *prior;
  if (counts)
    re.count_into(&model.zero[0][0][0], reinterpret_cast<std::uint32_t(*)[2]>(counts->data()));
}

// Codes node value x against its prediction (context ctx.level already set) and returns what the
// decoder will reconstruct: pred + step * q within tol, else x itself sent verbatim.
inline double code_node(RangeEncoder& re, ResidualModel& model, hjtab::coding::ResidualContext& ctx,
                        double x, double pred, double diff, bool has, double step, double inv,
                        double tol) {
  ctx.cls = hjtab::coding::context_class(diff, has, inv);
  ctx.convex = diff > 0;
  const double dq = (x - pred) * inv;
  if (std::fabs(dq) < kEscapeBound) {
    const auto q = static_cast<std::int64_t>(std::llround(dq));
    const double r = pred + step * static_cast<double>(q);
    if (std::fabs(r - x) <= tol) {
      encode_residual(re, model, ctx, false, q, 0.0);
      return r;
    }
  }
  encode_residual(re, model, ctx, true, 0, x);  // keeps the bound whatever happens
  return x;
}

// One plain tile's stream (mode byte, residuals of interp_order) for the box's values orig;
// rec (optional) receives the reconstruction.
std::vector<unsigned char> encode_tile(std::size_t d, const Box& box, std::uint32_t wrap,
                                       const std::vector<double>& orig, double tol, double step,
                                       int predictor, int scheme,
                                       const ResidualModel* prior = nullptr,
                                       Counts* counts = nullptr,
                                       std::vector<double>* rec = nullptr);

// The prior block (docs/format.md, HJT_TILED_PRIOR) from the counts, and the model it decodes to.
std::vector<unsigned char> make_prior(const Counts& counts, ResidualModel& prior);

inline std::size_t total_size(const std::vector<std::vector<unsigned char>>& streams) {
  std::size_t t = 0;
  for (const auto& s : streams) t += s.size();
  return t;
}

}  // namespace hjtab::compress::detail
