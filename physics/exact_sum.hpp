// SPDX-License-Identifier: GPL-3.0-or-later
// An order-independent sum of doubles: every term is added exactly into a long fixed-point
// accumulator (Kulisch's idea; U. Kulisch, Computer Arithmetic and Validity, de Gruyter 2008,
// ch. 8), and the total is rounded once, to nearest with ties to even. The result is the
// correctly rounded exact sum, so it does not depend on the order of the terms nor on how they
// are split into partial sums (threads, blocks, or the ranks of a distributed run, whose
// accumulators merge by integer addition). The price is a few nanoseconds a term against one
// for a plain sum: for sums that steer the run (the kinetic energy of a settle test, the
// interface force of a load test) and the energy account, not for inner loops.
//
// Layout: the binary point sits below bit 0 of digit 0 at 2^-1074 (the smallest subnormal), and
// digit k holds the bits [32 k, 32 k + 32) of the fixed-point integer N, sum = N 2^-1074. Digits
// are signed 64-bit and hold carries until normalize(): a term touches three digits with values
// below 2^32, so 2^30 terms fit before a carry pass (done automatically). Infinities and NaN
// are counted apart: the result is NaN if a NaN or both infinities were added, else the
// infinity, as a plain sum would give.
#pragma once
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace gouge {

class ExactSum {
 public:
  // Bits 0 .. 2045 + 85 of the terms, 64 bits of headroom for the carries of the largest sums.
  static constexpr int kDigits = 69;

  void add(double x) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
    const int biased = static_cast<int>((bits >> 52) & 0x7ff);
    std::uint64_t mant = bits & ((std::uint64_t{1} << 52) - 1);
    if (biased == 0x7ff) {  // infinity or NaN
      if (mant != 0) nan_ = true;
      else if (bits >> 63) neg_inf_ = true;
      else pos_inf_ = true;
      return;
    }
    if (mant == 0 && biased == 0) return;  // +0.0, -0.0
    // x = mant 2^(e - 1074) with e = biased - 1 for normal numbers (the hidden bit added).
    int offset = 0;
    if (biased != 0) {
      mant |= std::uint64_t{1} << 52;
      offset = biased - 1;
    }
    const int d = offset >> 5, s = offset & 31;
    // v = mant 2^s < 2^85 in three 32-bit pieces (the low 64 bits of the shift give two)
    const std::uint64_t v = mant << s;
    const auto lo = static_cast<std::int64_t>(v & 0xffffffffu);
    const auto mid = static_cast<std::int64_t>(v >> 32);
    const auto hi = static_cast<std::int64_t>((mant >> 1) >> (63 - s));  // s = 0: nothing
    const std::int64_t neg = -static_cast<std::int64_t>(bits >> 63);  // 0, or -1 for x < 0
    digit_[d] += (lo ^ neg) - neg;
    digit_[d + 1] += (mid ^ neg) - neg;
    digit_[d + 2] += (hi ^ neg) - neg;
    if (++pending_ == kCarryEvery) normalize();
  }

  // Adds another accumulator (any order of merges gives the same total).
  void add(const ExactSum& o) {
    for (int k = 0; k < kDigits; ++k) digit_[k] += o.digit_[k];
    nan_ = nan_ || o.nan_;
    pos_inf_ = pos_inf_ || o.pos_inf_;
    neg_inf_ = neg_inf_ || o.neg_inf_;
    pending_ += o.pending_ + 1;
    if (pending_ >= kCarryEvery) normalize();
  }

  // Carries moved up: digits 0 .. kDigits-2 in [0, 2^32), the top digit signed.
  void normalize() {
    for (int k = 0; k + 1 < kDigits; ++k) {
      const std::int64_t carry = digit_[k] >> 32;  // floor division by 2^32
      digit_[k] -= carry * (std::int64_t{1} << 32);
      digit_[k + 1] += carry;
    }
    pending_ = 0;
  }

  // The exact sum rounded to nearest, ties to even.
  double value() const {
    if (nan_ || (pos_inf_ && neg_inf_)) return std::numeric_limits<double>::quiet_NaN();
    if (pos_inf_) return std::numeric_limits<double>::infinity();
    if (neg_inf_) return -std::numeric_limits<double>::infinity();
    ExactSum a = *this;
    a.normalize();
    bool negative = a.digit_[kDigits - 1] < 0;
    if (negative) {  // magnitude: two's complement over the digits, then normalized again
      for (int k = 0; k < kDigits; ++k) a.digit_[k] = -a.digit_[k];
      a.normalize();
    }
    int top = kDigits - 1;
    while (top >= 0 && a.digit_[top] == 0) --top;
    if (top < 0) return 0.0;
    const int msb = 32 * top + 63 - std::countl_zero(static_cast<std::uint64_t>(a.digit_[top]));
    if (msb > 1074 + 1023) return negative ? -std::numeric_limits<double>::infinity()
                                           : std::numeric_limits<double>::infinity();
    // bit(i) of the magnitude, for the rounding below
    auto bit = [&](int i) -> std::uint64_t {
      return (static_cast<std::uint64_t>(a.digit_[i >> 5]) >> (i & 31)) & 1u;
    };
    double r;
    if (msb < 53) {  // subnormal or small: exact in a double (N < 2^53), times 2^-1074
      std::uint64_t n = 0;
      for (int i = msb; i >= 0; --i) n = (n << 1) | bit(i);
      r = std::ldexp(static_cast<double>(n), -1074);
    } else {
      // The 53 bits [msb - 52, msb], then round on bit msb - 53 and the sticky bits below it.
      std::uint64_t m = 0;
      for (int i = msb; i >= msb - 52; --i) m = (m << 1) | bit(i);
      const int low = msb - 53;
      const std::uint64_t guard = bit(low);
      bool sticky = false;
      for (int k = 0; k < kDigits && 32 * k < low && !sticky; ++k) {
        const int end = std::min(32 * k + 32, low);  // bits [32 k, end) lie below the guard
        const std::uint64_t mask = end - 32 * k == 32 ? 0xffffffffu : ((std::uint64_t{1} << (end - 32 * k)) - 1);
        sticky = (static_cast<std::uint64_t>(a.digit_[k]) & mask) != 0;
      }
      if (guard && (sticky || (m & 1u))) ++m;  // may carry to 2^53: ldexp takes it exactly
      // msb - 52 - 1074 is at most 971 + 53 + headroom: ldexp overflows to infinity as a
      // rounded sum beyond DBL_MAX would.
      r = std::ldexp(static_cast<double>(m), msb - 52 - 1074);
    }
    return negative ? -r : r;
  }

  const std::array<std::int64_t, kDigits>& digits() const { return digit_; }

  // As kWords integers whose element-wise sum over several accumulators packs their merged sum
  // (digits after a carry pass, then 0/1 flags for NaN, +inf and -inf terms, which summed count
  // the accumulators that had one): what a distributed reduction adds (MPI_SUM over int64), for
  // any number of ranks below 2^31.
  static constexpr int kWords = kDigits + 3;
  void pack(std::int64_t* out) const {
    ExactSum a = *this;
    a.normalize();
    for (int k = 0; k < kDigits; ++k) out[k] = a.digit_[k];
    out[kDigits] = nan_ ? 1 : 0;
    out[kDigits + 1] = pos_inf_ ? 1 : 0;
    out[kDigits + 2] = neg_inf_ ? 1 : 0;
  }
  static ExactSum unpack(const std::int64_t* in) {
    ExactSum a;
    for (int k = 0; k < kDigits; ++k) a.digit_[k] = in[k];
    a.nan_ = in[kDigits] != 0;
    a.pos_inf_ = in[kDigits + 1] != 0;
    a.neg_inf_ = in[kDigits + 2] != 0;
    a.normalize();
    return a;
  }

 private:
  static constexpr int kCarryEvery = 1 << 30;
  std::array<std::int64_t, kDigits> digit_{};
  int pending_ = 0;
  bool nan_ = false, pos_inf_ = false, neg_inf_ = false;
};

}  // namespace gouge
