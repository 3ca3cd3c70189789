// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the broad-phase contact search (docs/physics.md section 3): the size-grouped grid search
// returns exactly the brute-force pair list on random mixed-size scenes and dense packings, its
// work grows linearly (counted, not timed), and degenerate inputs are handled.
#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "physics/grid_search.hpp"
#include "systems/system.hpp"

using namespace gouge;

namespace {

struct Scene {
  std::vector<double> x, y;
  std::vector<std::int32_t> n0, n1, n2, body, candidates;

  std::int32_t add_node(double px, double py) {
    x.push_back(px);
    y.push_back(py);
    return static_cast<std::int32_t>(x.size() - 1);
  }
  std::int32_t add_tri(std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t bd, bool cand = true) {
    n0.push_back(a), n1.push_back(b), n2.push_back(c), body.push_back(bd);
    const auto e = static_cast<std::int32_t>(n0.size() - 1);
    if (cand) candidates.push_back(e);
    return e;
  }
  std::int32_t add_tri(double ax, double ay, double bx, double by, double cx, double cy,
                       std::int32_t bd, bool cand = true) {
    return add_tri(add_node(ax, ay), add_node(bx, by), add_node(cx, cy), bd, cand);
  }
  // Unit-free square [px, px + s] x [py, py + s] as two triangles sharing nodes.
  void add_square(double px, double py, double s, std::int32_t bd) {
    const auto a = add_node(px, py), b = add_node(px + s, py), c = add_node(px + s, py + s),
               d = add_node(px, py + s);
    add_tri(a, b, c, bd);
    add_tri(a, c, d, bd);
  }
  SearchInput input(double margin) const { return {x, y, n0, n1, n2, body, candidates, margin}; }
};

bool strictly_sorted(const std::vector<CandidatePair>& p) {
  for (std::size_t k = 1; k < p.size(); ++k)
    if (!(p[k - 1].a < p[k].a || (p[k - 1].a == p[k].a && p[k - 1].b < p[k].b))) return false;
  return true;
}

// Bodies of 3-8 random triangles, body sizes log-uniform over a factor `spread`, scattered in a
// box so that some overlap; about 85% of the elements are contact-capable.
Scene random_scene(unsigned seed, int bodies, double spread, double box) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  for (int b = 0; b < bodies; ++b) {
    const double cx = box * u(rng), cy = box * u(rng);
    const double size = std::exp(std::log(spread) * u(rng));  // 1 .. spread
    const int tris = 3 + static_cast<int>(rng() % 6);
    for (int t = 0; t < tris; ++t) {
      auto p = [&] { return size * (2.0 * u(rng) - 1.0); };
      const double ox = cx + p(), oy = cy + p();
      const double k = 0.1 + 0.9 * u(rng);  // triangles a bit smaller than the body
      s.add_tri(ox, oy, ox + k * p(), oy + k * p(), ox + k * p(), oy + k * p(), b, u(rng) < 0.85);
    }
  }
  return s;
}

// m x m touching square bodies of side `side` (two triangles each), every body its own.
Scene square_pack(int m, double side) {
  Scene s;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) s.add_square(i * side, j * side, side, j * m + i);
  return s;
}

}  // namespace

TEST_SUITE("contact_search") {
  TEST_CASE("random mixed-size scenes: grid search equals brute force (6 seeds x 4 margins)") {
    SearchScratch scratch;  // shared across scenes: warm buffers must not leak state
    std::vector<CandidatePair> grid, brute;
    for (unsigned seed = 1; seed <= 6; ++seed) {
      const Scene s = random_scene(seed, 70, 200.0, 600.0);
      REQUIRE(s.n0.size() > 300);
      for (const double margin : {0.0, 0.3, 4.0, 60.0}) {
        CAPTURE(seed);
        CAPTURE(margin);
        find_pairs(s.input(margin), scratch, grid);
        find_pairs_brute_force(s.input(margin), brute);
        CHECK(brute.size() > 0);
        if (margin < 10) CHECK(scratch.groups >= 4);  // the size spread makes several groups
        CHECK(grid == brute);
        CHECK(strictly_sorted(grid));
      }
    }
  }

  TEST_CASE("size spread of 1e4 and tiny elements among coarse ones") {
    SearchScratch scratch;
    std::vector<CandidatePair> grid, brute;
    for (unsigned seed = 11; seed <= 15; ++seed) {
      const Scene s = random_scene(seed, 120, 1.0e4, 3000.0);
      for (const double margin : {0.0, 1.0, 100.0}) {
        CAPTURE(seed);
        find_pairs(s.input(margin), scratch, grid);
        find_pairs_brute_force(s.input(margin), brute);
        CHECK(grid == brute);
      }
    }
  }

  TEST_CASE("pairs within one body are excluded and the output is sorted and unique") {
    Scene s;
    // Body 0: a fan of overlapping triangles; body 1: one triangle over all of them.
    for (int k = 0; k < 10; ++k) s.add_tri(0.0, 0.0, 1.0 + 0.1 * k, 0.0, 0.0, 1.0 + 0.1 * k, 0);
    s.add_tri(0.2, 0.2, 0.6, 0.2, 0.2, 0.6, 1);
    s.add_tri(5.0, 5.0, 6.0, 5.0, 5.0, 6.0, 1);  // far away, same body 1
    SearchScratch scratch;
    std::vector<CandidatePair> out;
    find_pairs(s.input(0.01), scratch, out);
    REQUIRE(out.size() == 10);  // each of body 0's triangles with the first of body 1
    for (std::size_t k = 0; k < out.size(); ++k) {
      CHECK(out[k].a == static_cast<std::int32_t>(k));
      CHECK(out[k].b == 10);
      CHECK(s.body[out[k].a] != s.body[out[k].b]);
    }
    CHECK(strictly_sorted(out));
    std::vector<CandidatePair> brute;
    find_pairs_brute_force(s.input(0.01), brute);
    CHECK(out == brute);

    // Random scenes: no same-body pair, a < b, strictly sorted.
    const Scene r = random_scene(7, 80, 50.0, 200.0);
    find_pairs(r.input(2.0), scratch, out);
    REQUIRE(out.size() > 100);
    bool ok = true;
    for (const auto& p : out) ok = ok && p.a < p.b && r.body[p.a] != r.body[p.b];
    CHECK(ok);
    CHECK(strictly_sorted(out));
  }

  TEST_CASE("non-candidate elements never appear") {
    Scene s;
    s.add_tri(0, 0, 1, 0, 0, 1, 0);
    s.add_tri(0, 0, 1, 0, 0, 1, 1, /*cand=*/false);  // interior element of body 1
    s.add_tri(0, 0, 1, 0, 0, 1, 2);
    SearchScratch scratch;
    std::vector<CandidatePair> out;
    find_pairs(s.input(0.0), scratch, out);
    REQUIRE(out.size() == 1);
    CHECK(out[0] == CandidatePair{0, 2});
  }

  TEST_CASE("dense square packing equals brute force and bounding-box tests grow linearly") {
    SearchScratch scratch;
    std::vector<CandidatePair> grid, brute;
    for (const int m : {20, 50, 100}) {
      const Scene s = square_pack(m, 1.0e-4);
      for (const double margin : {0.0, 1.0e-5}) {
        CAPTURE(m);
        CAPTURE(margin);
        find_pairs(s.input(margin), scratch, grid);
        if (m <= 50) {  // brute force is O(N^2): the largest pack is checked analytically
          find_pairs_brute_force(s.input(margin), brute);
          CHECK(grid == brute);
        }
        CHECK(strictly_sorted(grid));
        bool neighbours = true;
        for (const auto& p : grid) {
          const int ba = s.body[p.a], bb = s.body[p.b];
          neighbours = neighbours && std::abs(ba % m - bb % m) <= 1 && std::abs(ba / m - bb / m) <= 1;
        }
        CHECK(neighbours);
        // Every body touches its 8 neighbours: (m-1)^2 * 2 diagonal + 2 m (m-1) side contacts,
        // each between 2 x 2 triangles; with a small margin every box overlaps the neighbours'
        // (without one, touching depends on the rounding of i * side). Unique pairs between
        // neighbours only, as many as all neighbour pairs: exactly the right set.
        const std::size_t contacts = 2 * m * (m - 1) + 2 * (m - 1) * (m - 1);
        if (margin > 0) CHECK(grid.size() == 4 * contacts);
        CHECK(scratch.cells <= 4 * s.candidates.size() + scratch.groups);
      }
    }
    // Linear work at constant density: N and 4N elements.
    std::size_t tests[3] = {};
    const int sizes[3] = {50, 100, 200};
    for (int k = 0; k < 3; ++k) {
      const Scene s = square_pack(sizes[k], 1.0e-4);
      find_pairs(s.input(1.0e-5), scratch, grid);
      tests[k] = scratch.box_tests;
      MESSAGE("m = " << sizes[k] << ": N = " << s.candidates.size() << ", box tests = " << tests[k]
                     << ", cells = " << scratch.cells << ", groups = " << scratch.groups);
    }
    CHECK(static_cast<double>(tests[1]) / static_cast<double>(tests[0]) < 5.0);
    CHECK(static_cast<double>(tests[2]) / static_cast<double>(tests[1]) < 5.0);
    CHECK(static_cast<double>(tests[2]) / (2.0 * 200 * 200) < 40.0);  // O(1) per element
  }

  TEST_CASE("gouge-like mix: fine particle triangles between coarse plate triangles") {
    // 0.1 mm particle squares (each its own body) between two plates whose boundary layers are
    // 20 mm triangles: a factor 200 in size. The coarse plates must not inflate the fine grid.
    Scene s;
    const double f = 1.0e-4, c = 2.0e-2;
    const int m = 70;  // 70 x 70 particles in a 7 mm x 7 mm layer
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) s.add_square(i * f, j * f, f, 2 + j * m + i);
    for (int k = -1; k < 2; ++k) {
      s.add_tri(k * c, -c, (k + 1) * c, -c, (k + 0.5) * c, 0.0, 0);        // bottom plate
      s.add_tri(k * c, m * f + c, (k + 0.5) * c, m * f, (k + 1) * c, m * f + c, 1);  // top plate
    }
    SearchScratch scratch;
    std::vector<CandidatePair> grid, brute;
    for (const double margin : {0.0, 2.0e-5}) {
      find_pairs(s.input(margin), scratch, grid);
      find_pairs_brute_force(s.input(margin), brute);
      CHECK(grid == brute);
      CHECK(scratch.groups >= 2);
      CHECK(scratch.cells <= 4 * s.candidates.size() + scratch.groups);
      const double per_element =
          static_cast<double>(scratch.box_tests) / static_cast<double>(s.candidates.size());
      MESSAGE("gouge mix: N = " << s.candidates.size() << ", box tests per element = " << per_element);
      CHECK(per_element < 40.0);
    }
  }

  TEST_CASE("result and work independent of the thread count") {
    const Scene s = square_pack(100, 1.0);  // 20000 candidates: 5 blocks
    const Scene r = random_scene(3, 2000, 100.0, 3000.0);
    for (const Scene* sc : {&s, &r}) {
      SearchScratch s1, s2;
      std::vector<CandidatePair> one, many;
      {
        tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
        find_pairs(sc->input(0.05), s1, one);
      }
      find_pairs(sc->input(0.05), s2, many);
      CHECK(one == many);
      CHECK(s1.box_tests == s2.box_tests);
      std::vector<CandidatePair> brute;
      if (sc == &r) {
        find_pairs_brute_force(sc->input(0.05), brute);
        CHECK(one == brute);
      }
    }
  }

  TEST_CASE("degenerate inputs") {
    SearchScratch scratch;
    std::vector<CandidatePair> out{{1, 2}}, brute;

    Scene empty;
    find_pairs(empty.input(0.1), scratch, out);
    CHECK(out.empty());
    CHECK(scratch.box_tests == 0);

    Scene one;
    one.add_tri(0, 0, 1, 0, 0, 1, 0);
    find_pairs(one.input(0.1), scratch, out);
    CHECK(out.empty());

    // No candidates although elements exist.
    Scene none;
    none.add_tri(0, 0, 1, 0, 0, 1, 0, false);
    none.add_tri(0, 0, 1, 0, 0, 1, 1, false);
    find_pairs(none.input(0.1), scratch, out);
    CHECK(out.empty());

    // All candidates in one body, overlapping: nothing.
    const Scene same = [] {
      Scene s = random_scene(5, 40, 10.0, 20.0);
      for (auto& b : s.body) b = 0;
      return s;
    }();
    find_pairs(same.input(1.0), scratch, out);
    CHECK(out.empty());
    CHECK(scratch.box_tests > 0);

    // All nodes at one point: every two bodies pair, with and without margin.
    Scene point;
    for (int k = 0; k < 60; ++k) point.add_tri(0.5, 0.5, 0.5, 0.5, 0.5, 0.5, k / 2);
    for (const double margin : {0.0, 1.0e-3}) {
      find_pairs(point.input(margin), scratch, out);
      find_pairs_brute_force(point.input(margin), brute);
      CHECK(out == brute);
      CHECK(out.size() == 60 * 59 / 2 - 30);  // all pairs minus the 30 same-body ones
    }

    // Elements on one line (zero height boxes) and a zero-extent element among sized ones.
    Scene line;
    for (int k = 0; k < 50; ++k) line.add_tri(k, 0, k + 1.0, 0, k + 2.0, 0, k);
    line.add_tri(3, 0, 3, 0, 3, 0, 99);
    for (const double margin : {0.0, 0.5}) {
      find_pairs(line.input(margin), scratch, out);
      find_pairs_brute_force(line.input(margin), brute);
      CHECK(out == brute);
      CHECK(!out.empty());
    }

    // Negative margin is zero; a non-finite element takes no part.
    Scene bad;
    bad.add_tri(0, 0, 1, 0, 0, 1, 0);
    bad.add_tri(0.5, 0.5, 2, 0.5, 0.5, 2, 1);
    bad.add_tri(0, 0, std::numeric_limits<double>::quiet_NaN(), 0, 0, 1, 2);
    bad.add_tri(0, 0, std::numeric_limits<double>::infinity(), 0, 0, 1, 3);
    find_pairs(bad.input(-1.0), scratch, out);
    find_pairs_brute_force(bad.input(-1.0), brute);
    REQUIRE(out.size() == 1);
    CHECK(out[0] == CandidatePair{0, 1});
    CHECK(out == brute);

    // Far-apart clusters (huge empty bounding box): still exact, cells capped.
    Scene far = square_pack(10, 1.0);
    for (int k = 0; k < 10; ++k) far.add_square(1.0e9 + k, 1.0e9, 1.0, 1000 + k);
    find_pairs(far.input(0.1), scratch, out);
    find_pairs_brute_force(far.input(0.1), brute);
    CHECK(out == brute);
    CHECK(scratch.cells <= 4 * far.candidates.size() + scratch.groups);
  }

  TEST_CASE("max_displacement_since") {
    const std::size_t n = 3 * kBlock + 17;
    std::vector<double> x(n, 1.0), y(n, 2.0), xr(n, 1.0), yr(n, 2.0);
    CHECK(max_displacement_since(x, y, xr, yr) == 0.0);
    x[n - 5] += 3.0, y[n - 5] += 4.0;
    x[7] -= 1.0;
    CHECK(max_displacement_since(x, y, xr, yr) == doctest::Approx(5.0).epsilon(1e-15));
    {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
      CHECK(max_displacement_since(x, y, xr, yr) == doctest::Approx(5.0).epsilon(1e-15));
    }
    y[kBlock + 3] = std::numeric_limits<double>::quiet_NaN();
    CHECK(std::isinf(max_displacement_since(x, y, xr, yr)));
    const std::vector<double> none;
    CHECK(max_displacement_since(none, none, none, none) == 0.0);
  }
}
