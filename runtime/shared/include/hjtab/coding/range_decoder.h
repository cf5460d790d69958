// Binary adaptive range decoder and the residual model of the TILED codec (docs/format.md).
// The encoder in compress/ mirrors it bit for bit; the verification after encoding proves it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace hjtab::coding {

inline constexpr int kProbBits = 15;
inline constexpr std::uint32_t kProbInit = 1u << (kProbBits - 1);
inline constexpr int kAdaptShift = 5;
inline constexpr std::uint32_t kTopValue = 1u << 24;
inline constexpr int kModelLevels = 16;  // interpolation levels with their own contexts
inline constexpr int kMagSlots = 16;     // unary exponent positions with their own contexts
inline constexpr int kEscapeExponent = 63;

class RangeDecoder {
 public:
  RangeDecoder(const unsigned char* p, const unsigned char* end) : p_(p), end_(end) {
    for (int i = 0; i < 5; ++i) code_ = (code_ << 8) | next();
  }
  std::uint32_t bit(std::uint16_t& prob) {
    const std::uint32_t bound = (range_ >> kProbBits) * prob;
    std::uint32_t b;
    if (code_ < bound) {
      range_ = bound;
      prob = static_cast<std::uint16_t>(prob + (((1u << kProbBits) - prob) >> kAdaptShift));
      b = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      prob = static_cast<std::uint16_t>(prob - (prob >> kAdaptShift));
      b = 1;
    }
    normalize();
    return b;
  }
  // Zero flags of nodes j.. (j < m), node i coded with probs[ctx[i]] (node j with
  // probs[ctx[j] + first]: the previous-nonzero context), with the coder's state in registers,
  // calling zero(i) for each 0: returns the first node whose flag is 1 (that bit consumed) or m.
  // The same arithmetic as bit().
  template <class Zero>
  std::uint32_t zero_run(std::uint16_t* probs, const std::int64_t* ctx, std::uint32_t j,
                         std::uint32_t m, std::uint32_t first, Zero&& zero) {
    std::uint32_t code = code_, range = range_;
    const unsigned char* p = p_;
    // The current context's probability stays in a register while the context repeats (no
    // store-to-load round trip through memory per node).
    std::int64_t cur = ctx[j] + first;
    std::uint32_t prob = probs[cur];
    for (;;) {
      const std::uint32_t bound = (range >> kProbBits) * prob;
      const bool one = code >= bound;
      if (one) {
        code -= bound;
        range -= bound;
        prob -= prob >> kAdaptShift;
      } else {
        range = bound;
        prob += ((1u << kProbBits) - prob) >> kAdaptShift;
        zero(j);
      }
      while (range < kTopValue) {
        range <<= 8;
        code = (code << 8) | (p < end_ ? *p++ : 0u);
      }
      if (one || ++j == m) break;
      const std::int64_t c = ctx[j];
      if (c != cur) {
        probs[cur] = static_cast<std::uint16_t>(prob);
        cur = c;
        prob = probs[c];
      }
    }
    probs[cur] = static_cast<std::uint16_t>(prob);
    code_ = code, range_ = range, p_ = p;
    return j;
  }
  // bit() and direct() written with masks and selects, for the sign and the low bits of a
  // residual, which are near-random (a branch on them mispredicts half the time): the same
  // arithmetic. direct_select compiles without branches; in bit_select GCC keeps some (measured:
  // still faster than bit() in the nonzero path).
  std::uint32_t bit_select(std::uint16_t& prob) {
    const std::uint32_t p = prob;
    const std::uint32_t bound = (range_ >> kProbBits) * p;
    const std::uint32_t b = code_ >= bound ? 1u : 0u;
    const std::uint32_t mask = 0u - b;
    code_ -= bound & mask;
    range_ = b ? range_ - bound : bound;
    prob = static_cast<std::uint16_t>(b ? p - (p >> kAdaptShift)
                                        : p + (((1u << kProbBits) - p) >> kAdaptShift));
    normalize();
    return b;
  }
  std::uint64_t direct_select(int count) {
    std::uint64_t v = 0;
    for (int i = 0; i < count; ++i) {
      range_ >>= 1;
      const std::uint32_t b = code_ >= range_ ? 1u : 0u;
      code_ -= range_ & (0u - b);
      v = (v << 1) | b;
      normalize();
    }
    return v;
  }
  std::uint64_t direct(int count) {
    std::uint64_t v = 0;
    for (int i = 0; i < count; ++i) {
      range_ >>= 1;
      std::uint32_t b = 0;
      if (code_ >= range_) {
        code_ -= range_;
        b = 1;
      }
      v = (v << 1) | b;
      normalize();
    }
    return v;
  }

 private:
  std::uint32_t next() { return p_ < end_ ? *p_++ : 0u; }  // past the end reads zeros, never faults
  void normalize() {
    while (range_ < kTopValue) {  // a 15-bit probability can shrink the range by more than 8 bits
      range_ <<= 8;
      code_ = (code_ << 8) | next();
    }
  }
  const unsigned char* p_;
  const unsigned char* end_;
  std::uint32_t code_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
};

inline constexpr int kClasses = 6;  // curvature classes of a node (context_class)

// Context class of a node from the predictor's curvature change diff against the level's step:
// 0-4 for |diff| / step below 1/16, 1/4, 1, 4 and above; 5 when the node has no such stencil.
// Read off the binary exponent without branches (the classes are powers of 4 apart).
inline int context_class(double diff, bool has, double inv_step) {
  const double r = diff * inv_step;
  std::uint64_t bits;
  std::memcpy(&bits, &r, sizeof bits);
  const int e =
      static_cast<int>((bits >> 52) & 0x7ffu) - 1023;  // floor(log2 |r|); r = 0 gives -1023
  int c = ((e + 4) >> 1) + 1;
  c = c < 0 ? 0 : c;
  c = c > 4 ? 4 : c;
  return has ? c : kClasses - 1;
}

// The context of one residual: interpolation level, curvature class, sign of the curvature change
// and whether the previous residual in coding order was nonzero.
struct ResidualContext {
  int level, cls, convex, prev_nz;
};

// Contexts of one tile: zero flag by (level, class, previous nonzero), sign by (class, sign of the
// curvature change), unary exponent by (level, class).
struct ResidualModel {
  std::uint16_t zero[kModelLevels][kClasses][2];
  std::uint16_t sign[kClasses][2];
  std::uint16_t mag[kModelLevels][kClasses][kMagSlots];
  void reset() {
    std::uint16_t* p = &zero[0][0][0];
    for (std::size_t i = 0; i < sizeof(ResidualModel) / 2; ++i) p[i] = kProbInit;
  }
};

// The TILED prior (HJT_TILED_PRIOR): for each of the model's kModelProbs probabilities in memory
// order, a present flag (adaptive, context: the previous flag) and, when present, kPriorBits
// direct bits q giving the probability (q << 3) | 4; absent ones keep even odds.
inline constexpr std::size_t kModelProbs = sizeof(ResidualModel) / sizeof(std::uint16_t);
inline constexpr int kPriorBits = 12;
inline std::uint16_t prior_probability(std::uint64_t q) {
  return static_cast<std::uint16_t>((q << (kProbBits - kPriorBits)) | 4u);
}
inline void decode_prior(const unsigned char* p, const unsigned char* end, ResidualModel& m) {
  m.reset();
  RangeDecoder rd(p, end);
  std::uint16_t present[2] = {static_cast<std::uint16_t>(kProbInit),
                              static_cast<std::uint16_t>(kProbInit)};
  std::uint32_t prev = 0;
  std::uint16_t* probs = &m.zero[0][0][0];
  for (std::size_t i = 0; i < kModelProbs; ++i)
    if ((prev = rd.bit(present[prev])) != 0) probs[i] = prior_probability(rd.direct(kPriorBits));
}

// The rest of a residual whose zero flag was 1 (c.prev_nz already set to 1): returns false and
// sets `raw` for an escaped (verbatim float64) node, else sets q.
inline bool decode_nonzero(RangeDecoder& rd, ResidualModel& m, const ResidualContext& c,
                           std::int64_t& q, double& raw) {
  const int level = c.level >= kModelLevels ? kModelLevels - 1 : c.level;
  const std::uint32_t negative = rd.bit(m.sign[c.cls][c.convex]);
  std::uint16_t* mag = m.mag[level][c.cls];
  int k = 0;
  while (k < kEscapeExponent && rd.bit(mag[k < kMagSlots ? k : kMagSlots - 1])) ++k;
  if (k == kEscapeExponent) {
    const std::uint64_t bits = rd.direct(64);
    std::memcpy(&raw, &bits, sizeof raw);
    return false;
  }
  const std::int64_t v = static_cast<std::int64_t>((std::uint64_t{1} << k) | rd.direct(k));
  q = negative ? -v : v;
  return true;
}

// decode_nonzero through bit_select / direct_select (the batched decoder's).
[[gnu::always_inline]] inline bool decode_nonzero_select(RangeDecoder& rd, ResidualModel& m,
                                                         const ResidualContext& c, std::int64_t& q,
                                                         double& raw) {
  const int level = c.level >= kModelLevels ? kModelLevels - 1 : c.level;
  const std::uint32_t negative = rd.bit_select(m.sign[c.cls][c.convex]);
  std::uint16_t* mag = m.mag[level][c.cls];
  int k = 0;
  while (k < kEscapeExponent && rd.bit_select(mag[k < kMagSlots ? k : kMagSlots - 1])) ++k;
  if (k == kEscapeExponent) {
    const std::uint64_t bits = rd.direct_select(64);
    std::memcpy(&raw, &bits, sizeof raw);
    return false;
  }
  const std::int64_t v = static_cast<std::int64_t>((std::uint64_t{1} << k) | rd.direct_select(k));
  q = negative ? -v : v;
  return true;
}

// One node of the node-by-node reference decoders (plain tiles, layered bricks): the encoder's
// code_node in reverse, from the prediction, the context level, the curvature change and the
// level's step. The zero flag (nearly every node) inline, the rest of a nonzero residual apart.
inline double decode_node(RangeDecoder& rd, ResidualModel& model, ResidualContext& ctx,
                          double pred, int level, double diff, bool has, double step,
                          double inv) {
  const int cls = context_class(diff, has, inv);
  const int lm = level >= kModelLevels ? kModelLevels - 1 : level;
  if (rd.bit(model.zero[lm][cls][ctx.prev_nz]) == 0) {
    ctx.prev_nz = 0;
    return pred + 0.0;  // = pred + step * 0, as the encoder computes it
  }
  ctx = {level, cls, diff > 0, 1};
  std::int64_t q;
  double raw;
  if (!decode_nonzero(rd, model, ctx, q, raw)) return raw;
  return pred + step * static_cast<double>(q);
}

}  // namespace hjtab::coding
