// SPDX-License-Identifier: GPL-3.0-or-later
// Comm over MPI (Open MPI from Debian; built when CMake finds it and GOUGE_MPI is not OFF).
// The C interface only (Open MPI's deprecated C++ bindings would need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdint>
#include <vector>

#include "engine/parallel/comm.hpp"
#include "engine/parallel/launch_env.hpp"

namespace gouge::parallel {

bool built_with_mpi() { return true; }

Comm::Comm(int& argc, char**& argv) {
  const LaunchEnv env = launch_env();
  if (!env.mpi) {  // a plain start (one process, no MPI_Init), or a step of processes that
    rank_ = env.rank;  // cannot find each other (srun without PMI): what the step says
    size_ = env.size;
    return;
  }
  int ready = 0;
  MPI_Initialized(&ready);
  if (!ready) {
    MPI_Init(&argc, &argv);
    initialised_ = true;
  }
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Comm::~Comm() {
  int done = 0;
  MPI_Finalized(&done);
  if (initialised_ && !done) MPI_Finalize();
}

void Comm::sum(std::span<ExactSum> sums) const {
  if (!active_ || size_ == 1 || sums.empty()) return;
  // Each accumulator as ExactSum::kWords integers: their sum over the ranks is the merged
  // accumulator (integer addition: the same on every rank, in any order).
  constexpr int w = ExactSum::kWords;
  std::vector<std::int64_t> words(sums.size() * w);
  for (std::size_t k = 0; k < sums.size(); ++k) sums[k].pack(words.data() + k * w);
  MPI_Allreduce(MPI_IN_PLACE, words.data(), static_cast<int>(words.size()), MPI_INT64_T, MPI_SUM,
                MPI_COMM_WORLD);
  for (std::size_t k = 0; k < sums.size(); ++k) sums[k] = ExactSum::unpack(words.data() + k * w);
}

double Comm::max(double v) const {
  if (active_ && size_ > 1) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return v;
}

bool Comm::any(bool v) const {
  int x = v ? 1 : 0;
  if (active_ && size_ > 1) MPI_Allreduce(MPI_IN_PLACE, &x, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return x != 0;
}

void Comm::barrier() const {
  if (active_ && size_ > 1) MPI_Barrier(MPI_COMM_WORLD);
}

}  // namespace gouge::parallel
