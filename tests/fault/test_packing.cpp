// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of the gouge packing: no overlaps, disks inside the region with the gap, exact size
// counts, seeded reproducibility, the paper's 2817-disk case, and the input errors.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "engine/errors.hpp"
#include "engine/fault/packing.hpp"

using namespace gouge;

namespace {

// Relative slack for the geometric checks: the packer compares with a fused multiply-add.
constexpr double kSlack = 1e-12;

PackingSpec paper_spec() {
  PackingSpec s;
  s.count = 2817;
  s.diameter_small = 1.2e-3;
  s.diameter_large = 1.6e-3;
  s.fraction_large = 0.5;
  s.x0 = 0.0;
  s.x1 = 0.5;
  s.y0 = 0.0;
  s.y1 = 0.025;
  s.min_gap = 0.0;
  s.seed = 20240611;
  return s;
}

// A few hundred disks in a small box, with a gap, at the given area fraction of the box.
PackingSpec small_spec(std::size_t count, double area_fraction, double gap) {
  PackingSpec s;
  s.count = count;
  s.diameter_small = 1.2e-3;
  s.diameter_large = 1.6e-3;
  s.fraction_large = 0.5;
  s.min_gap = gap;
  const double mean_area = 0.5 * std::numbers::pi * (0.36e-6 + 0.64e-6);
  const double width = 0.04;
  s.x0 = -0.01;
  s.x1 = s.x0 + width;
  s.y0 = 0.003;
  s.y1 = s.y0 + static_cast<double>(count) * mean_area / (area_fraction * width);
  s.seed = 7;
  return s;
}

bool clear_of(const Packing& p, std::size_t i, std::size_t j, double gap) {
  const double reach = p.radius[i] + p.radius[j] + gap;
  const double dx = p.x[i] - p.x[j];
  const double dy = p.y[i] - p.y[j];
  return dx * dx + dy * dy >= reach * reach * (1.0 - kSlack);
}

void check_inside(const PackingSpec& s, const Packing& p) {
  REQUIRE(p.x.size() == s.count);
  REQUIRE(p.y.size() == s.count);
  REQUIRE(p.radius.size() == s.count);
  const double tol = kSlack * std::max(s.x1 - s.x0, s.y1 - s.y0);
  std::size_t outside = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    const double reach = p.radius[i] + s.min_gap;
    if (p.x[i] - reach < s.x0 - tol || p.x[i] + reach > s.x1 + tol || p.y[i] - reach < s.y0 - tol ||
        p.y[i] + reach > s.y1 + tol)
      ++outside;
  }
  CHECK(outside == 0);
}

void check_counts(const PackingSpec& s, const Packing& p) {
  const auto expected_large =
      static_cast<std::size_t>(std::round(static_cast<double>(s.count) * s.fraction_large));
  const auto n_large = static_cast<std::size_t>(
      std::count(p.radius.begin(), p.radius.end(), 0.5 * s.diameter_large));
  const auto n_small = static_cast<std::size_t>(
      std::count(p.radius.begin(), p.radius.end(), 0.5 * s.diameter_small));
  CHECK(n_large == expected_large);
  CHECK(n_small == s.count - expected_large);
}

std::size_t brute_force_overlaps(const Packing& p, double gap) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    for (std::size_t j = i + 1; j < p.x.size(); ++j)
      if (!clear_of(p, i, j, gap)) ++bad;
  return bad;
}

// Overlap count with an independent bucket grid (cell = twice the largest radius + gap).
std::size_t grid_overlaps(const PackingSpec& s, const Packing& p) {
  const double cell = s.diameter_large + s.min_gap;
  std::map<std::pair<long, long>, std::vector<std::size_t>> buckets;
  auto key = [&](std::size_t i) {
    return std::pair<long, long>{static_cast<long>(std::floor((p.x[i] - s.x0) / cell)),
                                 static_cast<long>(std::floor((p.y[i] - s.y0) / cell))};
  };
  for (std::size_t i = 0; i < p.x.size(); ++i) buckets[key(i)].push_back(i);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const auto [kx, ky] = key(i);
    for (long dy = -1; dy <= 1; ++dy)
      for (long dx = -1; dx <= 1; ++dx) {
        const auto it = buckets.find({kx + dx, ky + dy});
        if (it == buckets.end()) continue;
        for (const std::size_t j : it->second)
          if (j > i && !clear_of(p, i, j, s.min_gap)) ++bad;
      }
  }
  return bad;
}

std::string error_of(const PackingSpec& s) {
  try {
    (void)pack_disks(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_SUITE("packing") {
  TEST_CASE("a few hundred disks with a gap: no overlaps (brute force) and all inside") {
    for (const double fraction : {0.2, 0.4, 0.45}) {
      CAPTURE(fraction);
      const PackingSpec s = small_spec(400, fraction, 0.05e-3);
      const Packing p = pack_disks(s);
      check_inside(s, p);
      check_counts(s, p);
      CHECK(brute_force_overlaps(p, s.min_gap) == 0);
    }
  }

  TEST_CASE("monodisperse disks near the accepted limit still pack without overlap") {
    PackingSpec s = small_spec(300, 0.495, 0.0);
    s.diameter_small = s.diameter_large;
    s.y1 = s.y0 + 300 * std::numbers::pi * 0.64e-6 / (0.495 * (s.x1 - s.x0));
    REQUIRE(packing_area_fraction(s) == doctest::Approx(0.495).epsilon(1e-9));
    const Packing p = pack_disks(s);
    check_inside(s, p);
    CHECK(brute_force_overlaps(p, 0.0) == 0);
  }

  TEST_CASE("large and small counts are exact") {
    for (const double share : {0.0, 0.3, 0.5, 0.77, 1.0}) {
      for (const std::size_t count : {std::size_t{1}, std::size_t{7}, std::size_t{301}}) {
        CAPTURE(share);
        CAPTURE(count);
        PackingSpec s = small_spec(count, 0.3, 0.0);
        s.fraction_large = share;
        s.y1 = std::max(s.y1, s.y0 + 0.002);
        const Packing p = pack_disks(s);
        check_counts(s, p);
      }
    }
    PackingSpec s = paper_spec();
    const Packing p = pack_disks(s);
    CHECK(std::count(p.radius.begin(), p.radius.end(), 0.8e-3) == 1409);
    CHECK(std::count(p.radius.begin(), p.radius.end(), 0.6e-3) == 1408);
  }

  TEST_CASE("sizes are mixed through the index order and not sorted") {
    const Packing p = pack_disks(paper_spec());
    const auto first_small = std::find(p.radius.begin(), p.radius.end(), 0.6e-3);
    CHECK(first_small - p.radius.begin() < 50);
    CHECK_FALSE(std::is_sorted(p.radius.begin(), p.radius.end()));
  }

  TEST_CASE("same seed gives identical output and another seed different output") {
    const PackingSpec s = small_spec(300, 0.4, 0.02e-3);
    const Packing a = pack_disks(s);
    const Packing b = pack_disks(s);
    CHECK(a.x == b.x);
    CHECK(a.y == b.y);
    CHECK(a.radius == b.radius);
    PackingSpec t = s;
    t.seed = s.seed + 1;
    const Packing c = pack_disks(t);
    CHECK(c.x != a.x);
    CHECK(c.y != a.y);
    CHECK(c.radius != a.radius);
  }

  TEST_CASE("the paper's gouge: 2817 disks of 1.2 and 1.6 mm in 500 mm x 25 mm") {
    const PackingSpec s = paper_spec();
    const auto start = std::chrono::steady_clock::now();
    const Packing p = pack_disks(s);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    MESSAGE("packed 2817 disks (area fraction " << packing_area_fraction(s) << ") in "
                                                << seconds * 1e3 << " ms");
    CHECK(packing_area_fraction(s) == doctest::Approx(0.354).epsilon(0.01));
    check_inside(s, p);
    check_counts(s, p);
    CHECK(grid_overlaps(s, p) == 0);
  }

  TEST_CASE("the paper's gouge with a gap: grid check of every pair") {
    PackingSpec s = paper_spec();
    s.min_gap = 0.1e-3;
    s.seed = 3;
    const Packing p = pack_disks(s);
    check_inside(s, p);
    CHECK(grid_overlaps(s, p) == 0);
  }

  TEST_CASE("a region too small for the disks is refused with a clear message") {
    PackingSpec s = paper_spec();
    s.y1 = 0.008;
    const std::string crowded = error_of(s);
    CHECK(crowded.find("too small") != std::string::npos);
    CHECK(crowded.find("2817 disks") != std::string::npos);
    CHECK(crowded.find("taller") != std::string::npos);

    s = paper_spec();
    s.y1 = 1.0e-3;
    const std::string thin = error_of(s);
    CHECK(thin.find("too small") != std::string::npos);
    CHECK(thin.find("wide and tall") != std::string::npos);

    s = paper_spec();
    s.y1 = 0.02;
    s.min_gap = 0.4e-3;
    CHECK(error_of(s).find("too small") != std::string::npos);
  }

  TEST_CASE("invalid parameters are named") {
    auto expect = [](PackingSpec s, const std::string& name) {
      CAPTURE(name);
      const std::string message = error_of(s);
      CAPTURE(message);
      CHECK(message.find(name) != std::string::npos);
      CHECK_THROWS_AS((void)packing_area_fraction(s), InputError);
    };
    PackingSpec s = paper_spec();
    s.count = 0;
    expect(s, "count");
    s = paper_spec();
    s.diameter_small = 0.0;
    expect(s, "diameter_small");
    s = paper_spec();
    s.diameter_large = -1.0e-3;
    expect(s, "diameter_large");
    s = paper_spec();
    s.diameter_large = std::numeric_limits<double>::quiet_NaN();
    expect(s, "diameter_large");
    s = paper_spec();
    s.diameter_small = 2.0e-3;
    expect(s, "must not exceed diameter_large");
    s = paper_spec();
    s.fraction_large = 1.5;
    expect(s, "fraction_large");
    s = paper_spec();
    s.fraction_large = -0.1;
    expect(s, "fraction_large");
    s = paper_spec();
    s.x1 = s.x0;
    expect(s, "x1");
    s = paper_spec();
    s.y1 = s.y0 - 1.0;
    expect(s, "y1");
    s = paper_spec();
    s.min_gap = -1e-6;
    expect(s, "min_gap");
  }
}
