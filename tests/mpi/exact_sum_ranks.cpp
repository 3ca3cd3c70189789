// SPDX-License-Identifier: GPL-3.0-or-later
// Run under mpirun with 1-4 ranks (CTest label mpi): the exact sums of the distributed engine's
// reductions (engine/parallel/comm.hpp) are bitwise the one-process sum however the terms are
// split between the ranks, while plain per-rank sums added together are not. Exit 0 on success,
// 1 with a message on the root rank otherwise.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "engine/parallel/comm.hpp"

using gouge::ExactSum;

int main(int argc, char** argv) {
  gouge::parallel::Comm comm(argc, argv);
  const int r = comm.rank(), n = comm.size();
  bool bad = false;
  long plain_differs = 0, cases = 0;
  for (int trial = 0; trial < 50; ++trial) {
    // The same terms on every rank: energies of very different sizes and signs, as in a step.
    std::mt19937_64 rng(1000 + static_cast<unsigned>(trial));
    std::lognormal_distribution<double> mag(0.0, 6.0);
    std::vector<double> terms(5000 + 37 * static_cast<std::size_t>(trial));
    for (auto& t : terms) t = (rng() & 1 ? 1.0 : -1.0) * mag(rng);
    ExactSum whole;
    for (double t : terms) whole.add(t);
    // This rank's share: contiguous strips (as the strips of the decomposition) for even
    // trials, every n-th term for odd ones.
    ExactSum mine[2];
    double plain = 0.0;
    const std::size_t len = terms.size();
    for (std::size_t i = 0; i < len; ++i) {
      const bool own = trial % 2 == 0 ? static_cast<int>(i * static_cast<std::size_t>(n) / len) == r
                                      : static_cast<int>(i % static_cast<std::size_t>(n)) == r;
      if (!own) continue;
      mine[0].add(terms[i]);
      mine[1].add(0.5 * terms[i]);
      plain += terms[i];
    }
    comm.sum(mine);
    const double want = whole.value();
    if (std::bit_cast<std::uint64_t>(mine[0].value()) != std::bit_cast<std::uint64_t>(want)) bad = true;
    if (mine[1].value() != 0.5 * want && std::isfinite(want)) bad = true;  // exact halves
    // The plain alternative: per-rank sums, then added in rank order.
    double plain_total = 0.0;
    for (int k = 0; k < n; ++k) {
      ExactSum one;
      one.add(k == r ? plain : 0.0);
      ExactSum all[1] = {one};
      comm.sum(all);  // broadcast rank k's partial (the others add zero)
      plain_total += all[0].value();
    }
    plain_differs += plain_total != want ? 1 : 0;
    ++cases;
  }
  // max and any
  if (comm.max(static_cast<double>(r)) != static_cast<double>(n - 1)) bad = true;
  if (!comm.any(r == n - 1) || comm.any(false)) bad = true;
  // With several ranks the plain alternative must have differed somewhere (else this test
  // would not tell exact sums from plain ones).
  if (n > 1 && plain_differs == 0) bad = true;
  bad = comm.any(bad);
  if (comm.root())
    std::printf("%d rank(s): %ld sums, exact %s; plain per-rank sums differed from the one-process "
                "sum in %ld\n", n, cases, bad ? "DIFFERED" : "bitwise the one-process sum",
                plain_differs);
  return bad ? 1 : 0;
}
