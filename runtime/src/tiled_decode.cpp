// TILED tile decoding. The batched decoder walks interp_order's rows in the same order, but
// predicts a whole row (its nodes depend only on nodes of earlier rows or passes) in a loop the
// compiler vectorises, then range-decodes the row's residuals in a tight serial loop.
#include "tiled_decode.h"

#include <cmath>
#include <cstring>

#include "hjtab/hjt_layout.h"
#include "interp_order.h"
#include "range_decoder.h"

namespace hjtab::detail {
namespace {

constexpr std::uint32_t kRowChunk = 128;  // nodes of a row predicted at once (stack buffers)
constexpr unsigned kNoStencil = (kClasses - 1) << 1;  // class_bits of a node without a stencil

// context_class and the sign of diff in one byte: class << 1 | (diff > 0) << 4. The classes
// are the binary exponent's bins, so comparisons with the powers of 2 give the same class; a NaN
// fails every comparison and lands in class 4 as its all-ones exponent does.
inline unsigned class_bits(double diff, double inv) {
  const double r = std::fabs(diff * inv);
  const unsigned c = static_cast<unsigned>(!(r < 0.0625)) + static_cast<unsigned>(!(r < 0.25)) +
                     static_cast<unsigned>(!(r < 1.0)) + static_cast<unsigned>(!(r < 4.0));
  return (c << 1) | (diff > 0 ? 16u : 0u);
}

struct Stencil {
  std::int64_t oa, ob, oa3, ob3;
  bool hasb, left, right;
};

// interp_order's per-node stencil (edges, wrap seams), written to the row buffers.
template <int P>
inline void fill_node(const double* x, const Stencil& t, double inv, double& pred,
                      std::uint8_t& cb) {
  const double a = x[t.oa];
  const double b = t.hasb ? x[t.ob] : 0.0;
  const double a3 = t.left ? x[t.oa3] : 0.0;
  const double b3 = t.hasb && t.right ? x[t.ob3] : 0.0;
  double diff;
  bool has;
  pred = predict<P>(a, b, a3, b3, t.hasb, t.left, t.right, diff, has);
  cb = static_cast<std::uint8_t>(has ? class_bits(diff, inv) : kNoStencil);
}

// m nodes x[j * inner] with the full stencil at +-d, +-3d; kInner > 0 fixes the row stride.
template <int P, int kInner>
void fill_full(const double* __restrict x, std::int64_t d, std::int64_t inner_rt, std::uint32_t m,
               double inv, double* __restrict pred, std::uint8_t* __restrict cb) {
  const std::int64_t inner = kInner > 0 ? kInner : inner_rt;
  for (std::uint32_t j = 0; j < m; ++j) {
    const double* y = x + j * inner;
    double diff;
    bool has;
    pred[j] = predict<P>(y[-d], y[d], y[-3 * d], y[3 * d], true, true, true, diff, has);
    cb[j] = static_cast<std::uint8_t>(class_bits(diff, inv));
  }
}

template <int P>
class RowDecoder {
 public:
  RowDecoder(const unsigned char* p, const unsigned char* end, const double* steps,
             const double* inv, double* v)
      : rd_(p, end), steps_(steps), inv_(inv), v_(v) {
    model_.reset();
  }

  void run(std::uint32_t ndim, const std::uint32_t* e, const std::int64_t* str, std::uint32_t wrap);

 private:
  // The zero flags (nearly every node) of m predicted nodes x[j * inner] in one serial loop
  // with the coder's state in registers; a nonzero residual goes out of line.
  void decode_row(const double* pred, const std::uint8_t* cb, std::uint32_t m, double* x,
                  std::int64_t inner, int level) {
    RangeDecoder r = rd_;
    std::uint16_t* zl = &model_.zero[level >= kModelLevels ? kModelLevels - 1 : level][0][0];
    std::uint32_t pnz = prev_nz_;
    for (std::uint32_t j = 0; j < m; ++j, x += inner) {
      const unsigned c = cb[j];
      if (r.bit(zl[(c & 14u) | pnz]) == 0) {
        pnz = 0;
        *x = pred[j] + 0.0;  // = pred + steps[level] * 0, as the encoder computes it
        continue;
      }
      pnz = 1;
      rd_ = r;
      *x = nonzero(pred[j], level, c);
      r = rd_;
    }
    rd_ = r;
    prev_nz_ = pnz;
  }

  [[gnu::noinline]] double nonzero(double pred, int level, unsigned c) {
    const ResidualContext ctx{level, static_cast<int>((c >> 1) & 7u), static_cast<int>(c >> 4), 1};
    std::int64_t q;
    double raw;
    if (!decode_nonzero(rd_, model_, ctx, q, raw)) return raw;
    return pred + steps_[level] * static_cast<double>(q);
  }

  RangeDecoder rd_;
  ResidualModel model_;
  std::uint32_t prev_nz_ = 0;
  const double* steps_;
  const double* inv_;
  double* v_;
  double pred_[kRowChunk];
  std::uint8_t cb_[kRowChunk];
};

// The traversal of interp_order_p (same rows, same order, same stencils), row by row.
template <int P>
void RowDecoder<P>::run(std::uint32_t ndim, const std::uint32_t* e, const std::int64_t* str,
                        std::uint32_t wrap) {
  std::uint32_t need = 1;
  for (std::uint32_t k = 0; k < ndim; ++k) {
    const std::uint32_t nk = (wrap >> k) & 1u ? e[k] : e[k] - 1;
    need = nk > need ? nk : need;
  }
  std::uint32_t s = 1;
  int top = 0;
  while (s < need) s <<= 1, ++top;
  std::uint32_t start[HJT_MAX_DIMS], step[HJT_MAX_DIMS], idx[HJT_MAX_DIMS];
  const std::uint32_t last = ndim - 1;
  auto rows = [&](auto&& row) {
    for (std::uint32_t k = 0; k < ndim; ++k) {
      if (start[k] >= e[k]) return;
      idx[k] = start[k];
    }
    for (;;) {
      std::int64_t off = 0;
      for (std::uint32_t k = 0; k < last; ++k) off += idx[k] * str[k];
      row(off + std::int64_t{start[last]} * str[last]);
      std::uint32_t k = last;
      while (k-- > 0) {
        idx[k] += step[k];
        if (idx[k] < e[k]) break;
        idx[k] = start[k];
      }
      if (k == static_cast<std::uint32_t>(-1)) return;
    }
  };
  for (std::uint32_t k = 0; k < ndim; ++k) start[k] = 0, step[k] = s;
  double prev = 0.0;
  const std::int64_t anchor_inner = std::int64_t{s} * str[last];
  const std::uint8_t no_stencil = kNoStencil;
  rows([&](std::int64_t off) {
    for (std::uint32_t i = 0; i < e[last]; i += s, off += anchor_inner) {
      decode_row(&prev, &no_stencil, 1, v_ + off, 0, top + 1);
      prev = v_[off];
    }
  });
  for (std::uint32_t h = s / 2, level = top - 1; h >= 1; h /= 2, --level) {
    const int lev = static_cast<int>(level);
    const double inv = inv_[lev];
    for (std::uint32_t k = 0; k < ndim; ++k) {
      for (std::uint32_t j = 0; j < ndim; ++j) {
        start[j] = j == k ? h : 0;
        step[j] = j < k ? h : 2 * h;
      }
      const std::int64_t d = std::int64_t{h} * str[k];
      const bool wk = (wrap >> k) & 1u;
      const std::uint32_t ek = e[k], mask = ek - 1;
      const std::int64_t inner = std::int64_t{step[last]} * str[last];
      auto stencil = [&](std::uint32_t i) {
        Stencil t;
        if (wk && (i < 3 * h || i + 3 * h >= ek)) {
          auto rel = [&](std::uint32_t m) {
            return (static_cast<std::int64_t>((i + m * h) & mask) - std::int64_t{i}) * str[k];
          };
          t = {rel(static_cast<std::uint32_t>(-1)), rel(1u), rel(static_cast<std::uint32_t>(-3)),
               rel(3u), true, true, true};
        } else {
          t = {-d, d, -3 * d, 3 * d, i + h < ek, i >= 3 * h, i + 3 * h < ek};
        }
        return t;
      };
      auto full = [&](double* x, std::int64_t dd, std::uint32_t m, double* pred,
                      std::uint8_t* cb) {
        if (inner == 2)
          fill_full<P, 2>(x, dd, 2, m, inv, pred, cb);
        else
          fill_full<P, 0>(x, dd, inner, m, inv, pred, cb);
      };
      if (k != last) {  // i is fixed along a row: one stencil per row
        const std::uint32_t total = (e[last] + step[last] - 1) / step[last];
        rows([&](std::int64_t off) {
          const Stencil t = stencil(idx[k]);
          const bool interior = t.oa == -d && t.ob == d && t.oa3 == -3 * d && t.ob3 == 3 * d &&
                                t.hasb && t.left && t.right;
          for (std::uint32_t j0 = 0; j0 < total; j0 += kRowChunk) {
            const std::uint32_t m = total - j0 < kRowChunk ? total - j0 : kRowChunk;
            double* x = v_ + off + j0 * inner;
            if (interior) {
              full(x, d, m, pred_, cb_);
            } else {
              for (std::uint32_t j = 0; j < m; ++j) fill_node<P>(x + j * inner, t, inv, pred_[j], cb_[j]);
            }
            decode_row(pred_, cb_, m, x, inner, lev);
          }
        });
      } else {  // the row runs along k: nodes i = h + 2hj, edge ones take their own stencil
        const std::uint32_t total = (ek - h + 2 * h - 1) / (2 * h);
        const std::uint32_t ilo = total < 1 ? total : 1;  // i = h < 3h: an edge node
        std::uint32_t ihi = ek > 4 * h ? (ek - 4 * h + 2 * h - 1) / (2 * h) : 0;  // i + 3h < ek
        ihi = ihi < ilo ? ilo : ihi > total ? total : ihi;
        rows([&](std::int64_t off) {
          for (std::uint32_t j0 = 0; j0 < total; j0 += kRowChunk) {
            const std::uint32_t j1 = total - j0 < kRowChunk ? total : j0 + kRowChunk;
            double* x = v_ + off + j0 * inner;
            const std::uint32_t a = ilo > j0 ? (ilo < j1 ? ilo : j1) : j0;
            const std::uint32_t b = ihi > a ? (ihi < j1 ? ihi : j1) : a;
            for (std::uint32_t j = j0; j < a; ++j)
              fill_node<P>(x + (j - j0) * inner, stencil(h + 2 * h * j), inv, pred_[j - j0],
                           cb_[j - j0]);
            if (b > a) full(x + (a - j0) * inner, d, b - a, pred_ + (a - j0), cb_ + (a - j0));
            for (std::uint32_t j = b; j < j1; ++j)
              fill_node<P>(x + (j - j0) * inner, stencil(h + 2 * h * j), inv, pred_[j - j0],
                           cb_[j - j0]);
            decode_row(pred_, cb_, j1 - j0, x, inner, lev);
          }
        });
      }
    }
    if (h == 1) break;
  }
}

struct TileMode {
  int predictor;
  double steps[kMaxLevels], inv[kMaxLevels];
};

TileMode tile_mode(const unsigned char* p, const unsigned char* end, double step) {
  TileMode m;
  const unsigned mode = end > p ? p[0] : 0u;
  level_steps(step, static_cast<int>((mode >> 2) & 3u), m.steps);
  for (int l = 0; l < kMaxLevels; ++l) m.inv[l] = 1.0 / m.steps[l];
  m.predictor =
      static_cast<int>(mode & 3u) < kPredictors ? static_cast<int>(mode & 3u) : kPredLinear;
  return m;
}

template <int P>
void decode_batched(const unsigned char* p, const unsigned char* end, std::uint32_t ndim,
                    const std::uint32_t* ext, std::uint32_t wrap, const TileMode& m, double* out,
                    const std::int64_t* ostr) {
  RowDecoder<P> dec(p + 1, end, m.steps, m.inv, out);
  dec.run(ndim, ext, ostr, wrap);
}

}  // namespace

void decode_tile_stream(const unsigned char* p, const unsigned char* end, std::uint32_t ndim,
                        const std::uint32_t* ext, std::uint32_t wrap, double step, double* out,
                        const std::int64_t* ostr) {
  const TileMode m = tile_mode(p, end, step);
  switch (m.predictor) {
    case kPredCubic:
      return decode_batched<kPredCubic>(p, end, ndim, ext, wrap, m, out, ostr);
    case kPredEno:
      return decode_batched<kPredEno>(p, end, ndim, ext, wrap, m, out, ostr);
    default:
      return decode_batched<kPredLinear>(p, end, ndim, ext, wrap, m, out, ostr);
  }
}

void decode_tile_stream_reference(const unsigned char* p, const unsigned char* end,
                                  std::uint32_t ndim, const std::uint32_t* ext, std::uint32_t wrap,
                                  double step, double* out, const std::int64_t* ostr) {
  const TileMode m = tile_mode(p, end, step);
  RangeDecoder rd(p + 1, end);
  ResidualModel model;
  model.reset();
  ResidualContext ctx{0, 0, 0, 0};
  // The zero flag (nearly every node) inline; the rest of a nonzero residual out of line.
  interp_order(ndim, ext, ostr, m.predictor, wrap, out,
               [&](std::int64_t, double pred, int level, double diff, bool has) {
                 const int cls = context_class(diff, has, m.inv[level]);
                 const int lm = level >= kModelLevels ? kModelLevels - 1 : level;
                 if (rd.bit(model.zero[lm][cls][ctx.prev_nz]) == 0) {
                   ctx.prev_nz = 0;
                   return pred + 0.0;  // = pred + steps[level] * 0, as the encoder computes it
                 }
                 ctx = {level, cls, diff > 0, 1};
                 std::int64_t q;
                 double raw;
                 if (!decode_nonzero(rd, model, ctx, q, raw)) return raw;
                 return pred + m.steps[level] * static_cast<double>(q);
               });
}

}  // namespace hjtab::detail
