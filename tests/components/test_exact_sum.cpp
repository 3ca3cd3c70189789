// SPDX-License-Identifier: GPL-3.0-or-later
// ExactSum (physics/exact_sum.hpp): the correctly rounded sum, whatever the order or the split.
// Oracle: terms that are integers times 2^-60 with |N| < 2^100 in all, summed exactly as
// i128 and rounded by hand (ties to even) to a double; and the classic cancellations.
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "physics/exact_sum.hpp"

using gouge::ExactSum;

namespace {

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

double exact_of(const std::vector<double>& v) {
  ExactSum s;
  for (double x : v) s.add(x);
  return s.value();
}

// |n| 2^-60 rounded to nearest even, n an exact i128.
double round_int128(i128 n) {
  const bool neg = n < 0;
  u128 m = neg ? static_cast<u128>(-n) : static_cast<u128>(n);
  if (m == 0) return 0.0;
  int msb = 127;
  while (!((m >> msb) & 1)) --msb;
  double r;
  if (msb < 53) {
    r = std::ldexp(static_cast<double>(static_cast<std::uint64_t>(m)), -60);
  } else {
    const int low = msb - 53;
    std::uint64_t top = static_cast<std::uint64_t>(m >> (low + 1));
    const bool guard = (m >> low) & 1;
    const bool sticky = low > 0 && (m & ((static_cast<u128>(1) << low) - 1)) != 0;
    if (guard && (sticky || (top & 1))) ++top;
    r = std::ldexp(static_cast<double>(top), low + 1 - 60);
  }
  return neg ? -r : r;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

TEST_SUITE("components") {
  TEST_CASE("exact sum equals the correctly rounded sum of integer-scaled terms in any order") {
    std::mt19937_64 rng(12345);
    long checked = 0, differs_from_plain = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const int n = 1 + static_cast<int>(rng() % 300);
      const int bits = 10 + static_cast<int>(rng() % 80);  // terms up to 2^bits quanta
      std::vector<double> v;
      i128 exact = 0;
      for (int i = 0; i < n; ++i) {
        // a 53-bit odd-ish mantissa placed at a random height, so terms are exact doubles
        const std::uint64_t mant = (rng() >> 11) | 1u;
        const int shift = static_cast<int>(rng() % static_cast<std::uint64_t>(bits > 53 ? bits - 52 : 1));
        i128 q = static_cast<i128>(mant) << shift;
        if (bits <= 53) q >>= (53 - bits);
        if (rng() & 1) q = -q;
        exact += q;
        v.push_back(std::ldexp(static_cast<double>(q), -60));  // exact: q has <= 53 bits
      }
      const double want = round_int128(exact);
      CHECK(same_bits(exact_of(v), want));
      std::shuffle(v.begin(), v.end(), rng);
      CHECK(same_bits(exact_of(v), want));
      std::reverse(v.begin(), v.end());
      // split into three accumulators merged in another order
      ExactSum a, b, c;
      for (std::size_t i = 0; i < v.size(); ++i) (i % 3 == 0 ? a : i % 3 == 1 ? b : c).add(v[i]);
      c.add(a);
      c.add(b);
      CHECK(same_bits(c.value(), want));
      double plain = 0.0;
      for (double x : v) plain += x;
      differs_from_plain += plain != want ? 1 : 0;
      ++checked;
    }
    MESSAGE(checked << " sums; a plain left-to-right sum differed from the exact one in " << differs_from_plain);
    CHECK(differs_from_plain > 50);  // the oracle is not trivially met by plain summation
  }

  TEST_CASE("exact sum handles cancellation subnormals overflow and non-finite terms") {
    CHECK(exact_of({1e16, 1.0, -1e16}) == 1.0);
    CHECK(exact_of({1e308, 1e308, -1e308}) == 1e308);  // a plain sum overflows here
    CHECK(exact_of({1e308, 1e308}) == std::numeric_limits<double>::infinity());
    CHECK(exact_of({-1e308, -1e308}) == -std::numeric_limits<double>::infinity());
    const double tiny = std::numeric_limits<double>::denorm_min();
    CHECK(exact_of({tiny, tiny, tiny}) == 3 * tiny);
    CHECK(exact_of({1.0, tiny, -1.0}) == tiny);
    // 0.1 + 0.2 + 0.3 - 0.6 of the doubles themselves is 2^-54 + 2^-56 - ... exactly: below
    // the plain sum's 1.1e-16 and the same in any order
    const double e = exact_of({0.1, 0.2, 0.3, -0.6});
    CHECK(std::fabs(e) < 1e-16);
    CHECK(e == exact_of({-0.6, 0.3, 0.2, 0.1}));
    // ties to even: 2^53 + 1 is halfway between 2^53 and 2^53 + 2
    CHECK(exact_of({9007199254740992.0, 1.0}) == 9007199254740992.0);
    CHECK(exact_of({9007199254740992.0, 1.0, 1.0, 1.0}) == 9007199254740996.0);
    CHECK(exact_of({9007199254740994.0, 1.0}) == 9007199254740996.0);
    CHECK(exact_of({}) == 0.0);
    CHECK(!std::signbit(exact_of({-0.0, -0.0})));
    CHECK(std::isnan(exact_of({1.0, std::numeric_limits<double>::quiet_NaN()})));
    CHECK(std::isnan(exact_of({std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()})));
    CHECK(exact_of({std::numeric_limits<double>::infinity(), 1.0}) == std::numeric_limits<double>::infinity());
    // many terms, with carry passes in between (normalize(), which add() also runs every 2^30
    // terms), stay exact
    ExactSum s, t;
    for (int i = 0; i < 3'000'000; ++i) {
      s.add(i % 2 ? 0.75 : -0.25);
      t.add(i % 2 ? 0.75 : -0.25);
      if (i % 1000 == 999) t.normalize();
    }
    CHECK(s.value() == 750000.0);
    CHECK(t.value() == 750000.0);
    CHECK(s.digits() != t.digits());  // s carried nothing yet: a different, equivalent layout
  }
}

TEST_SUITE("components") {
  TEST_CASE("exact sums packed as integers merge by element-wise addition") {
    std::mt19937_64 rng(7);
    std::lognormal_distribution<double> mag(0.0, 8.0);
    ExactSum parts[3], whole;
    for (int i = 0; i < 30000; ++i) {
      const double x = (rng() & 1 ? 1.0 : -1.0) * mag(rng);
      parts[i % 3].add(x);
      whole.add(x);
    }
    parts[2].add(std::numeric_limits<double>::infinity());
    whole.add(std::numeric_limits<double>::infinity());
    std::int64_t words[3][ExactSum::kWords], total[ExactSum::kWords] = {};
    for (int k = 0; k < 3; ++k) {
      parts[k].pack(words[k]);
      for (int j = 0; j < ExactSum::kWords; ++j) total[j] += words[k][j];
    }
    CHECK(ExactSum::unpack(total).value() == whole.value());
    // and without the infinity: the finite total, bitwise
    ExactSum finite[2];
    for (int i = 0; i < 1000; ++i) finite[i % 2].add(std::ldexp(1.0 + i, -i % 90));
    std::int64_t a[ExactSum::kWords], b[ExactSum::kWords];
    finite[0].pack(a);
    finite[1].pack(b);
    for (int j = 0; j < ExactSum::kWords; ++j) a[j] += b[j];
    ExactSum merged = finite[0];
    merged.add(finite[1]);
    CHECK(same_bits(ExactSum::unpack(a).value(), merged.value()));
    CHECK(std::isfinite(merged.value()));
  }
}

TEST_SUITE("components") {
  TEST_CASE("exact sum of two doubles is the IEEE sum over the whole range of exponents") {
    // a + b in IEEE arithmetic is the correctly rounded exact sum: a complete oracle for two
    // terms, here over random bit patterns (every exponent, subnormals, both signs).
    std::mt19937_64 rng(99);
    long checked = 0;
    for (int i = 0; i < 200000; ++i) {
      double a = std::bit_cast<double>(rng()), b = std::bit_cast<double>(rng());
      if (i % 4 == 1) b = -a * (1.0 + std::ldexp(static_cast<double>(rng() % 1024), -52));  // cancel
      if (i % 4 == 2) b = std::ldexp(a, -static_cast<int>(rng() % 60));                     // near
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      ExactSum s;
      s.add(a);
      s.add(b);
      const double want = a + b;
      if (!std::isfinite(want)) {
        CHECK(s.value() == want);  // overflow to the same infinity
      } else if (want == 0.0) {
        CHECK(s.value() == 0.0);  // (exact sums give +0.0 for an exact zero)
      } else {
        CHECK(same_bits(s.value(), want));
      }
      ++checked;
    }
    CHECK(checked > 150000);
  }
}

