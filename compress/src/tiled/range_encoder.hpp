// Binary adaptive range encoder and residual coder: the mirror of runtime/src/range_decoder.h.
#pragma once
#include <cstdint>
#include <cstring>
#include <vector>

#include "hjtab/coding/range_decoder.h"

namespace hjtab::compress::detail {

using hjtab::coding::kAdaptShift;
using hjtab::coding::kEscapeExponent;
using hjtab::coding::kMagSlots;
using hjtab::coding::kModelLevels;
using hjtab::coding::kProbBits;
using hjtab::coding::kTopValue;
using hjtab::coding::ResidualModel;

class RangeEncoder {
 public:
  explicit RangeEncoder(std::vector<unsigned char>& out) : out_(out), start_(out.size()) {}
  // Counts each context's bits into counts[prob - base] (training a prior); null: no counting.
  void count_into(const std::uint16_t* base, std::uint32_t (*counts)[2]) {
    count_base_ = base, counts_ = counts;
  }
  void bit(std::uint16_t& prob, std::uint32_t b) {
    if (counts_) ++counts_[&prob - count_base_][b];
    const std::uint32_t bound = (range_ >> kProbBits) * prob;
    if (b == 0) {
      range_ = bound;
      prob = static_cast<std::uint16_t>(prob + (((1u << kProbBits) - prob) >> kAdaptShift));
    } else {
      low_ += bound;
      range_ -= bound;
      prob = static_cast<std::uint16_t>(prob - (prob >> kAdaptShift));
    }
    normalize();
  }
  void direct(std::uint64_t v, int count) {
    for (int i = count; i-- > 0;) {
      range_ >>= 1;
      if ((v >> i) & 1u) low_ += range_;
      normalize();
    }
  }
  // Ends the stream on the value in [low, low + range) with the most trailing zero bits, then
  // drops the zero bytes at the end: the decoder reads zeros past a stream's end anyway (saves
  // ~3 bytes a stream against writing all of low).
  void finish() {
    const std::uint64_t last = low_ + range_ - 1;
    for (int bits = 32; bits > 0; --bits) {
      const std::uint64_t v = last >> bits << bits;
      if (v >= low_) {
        low_ = v;
        break;
      }
    }
    for (int i = 0; i < 5; ++i) shift_low();
    while (out_.size() > start_ && out_.back() == 0) out_.pop_back();
  }

 private:
  void normalize() {
    while (range_ < kTopValue) {
      range_ <<= 8;
      shift_low();
    }
  }
  void shift_low() {
    if (static_cast<std::uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
      const auto carry = static_cast<unsigned char>(low_ >> 32);
      unsigned char temp = cache_;
      do {
        out_.push_back(static_cast<unsigned char>(temp + carry));
        temp = 0xFF;
      } while (--cache_size_ != 0);
      cache_ = static_cast<unsigned char>(low_ >> 24);
    }
    ++cache_size_;
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }
  std::vector<unsigned char>& out_;
  std::size_t start_;  // where this stream begins in out_
  const std::uint16_t* count_base_ = nullptr;
  std::uint32_t (*counts_)[2] = nullptr;
  std::uint64_t low_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  unsigned char cache_ = 0;
  std::uint64_t cache_size_ = 1;  // the first byte out is always 0; the decoder reads it too
};

// Codes one residual q (or an escaped verbatim value) in the decoder's context layout.
inline void encode_residual(RangeEncoder& re, ResidualModel& m, hjtab::coding::ResidualContext& c,
                            bool escape, std::int64_t q, double raw) {
  const int level = c.level >= kModelLevels ? kModelLevels - 1 : c.level;
  if (!escape && q == 0) {
    re.bit(m.zero[level][c.cls][c.prev_nz], 0);
    c.prev_nz = 0;
    return;
  }
  re.bit(m.zero[level][c.cls][c.prev_nz], 1);
  c.prev_nz = 1;
  re.bit(m.sign[c.cls][c.convex], escape ? 0 : q < 0);
  std::uint16_t* mp = m.mag[level][c.cls];
  const std::uint64_t mag = escape ? 0 : static_cast<std::uint64_t>(q < 0 ? -q : q);
  const int k = escape ? kEscapeExponent : 63 - __builtin_clzll(mag);
  for (int j = 0; j < k; ++j) re.bit(mp[j < kMagSlots ? j : kMagSlots - 1], 1);
  if (escape) {
    std::uint64_t bits;
    std::memcpy(&bits, &raw, sizeof bits);
    re.direct(bits, 64);
    return;
  }
  re.bit(mp[k < kMagSlots ? k : kMagSlots - 1], 0);
  re.direct(mag, k);  // the low k bits; direct() masks by position
}

}  // namespace hjtab::compress::detail
