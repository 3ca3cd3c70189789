// SPDX-License-Identifier: GPL-3.0-or-later
// The processes of a run (docs/mpi.md): one communicator, the reductions the step needs, and
// nothing else. Built over MPI when gouge is configured with GOUGE_MPI (engine/parallel/
// comm_mpi.cpp), else over one process (comm_serial.cpp) with the same interface, so the code
// above it does not branch on the build. A Comm is made once in main and passed down: no hidden
// global state beyond MPI's own.
#pragma once
#include <span>

#include "physics/exact_sum.hpp"

namespace gouge::parallel {

// True when this executable was built with MPI.
bool built_with_mpi();

class Comm {
 public:
  // Joins the run's processes: MPI_Init when built with MPI and started by an MPI launcher (its
  // environment says so: engine/parallel/launch_env.hpp), so that a plain start costs nothing.
  // Otherwise (built without MPI, or a Slurm step without PMI) rank and size are what the
  // environment says: a lone process that knows it has siblings, to refuse a launch it cannot
  // serve (reductions then see only this process). Finalises on destruction.
  Comm(int& argc, char**& argv);
  ~Comm();
  Comm(const Comm&) = delete;
  Comm& operator=(const Comm&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  // Every rank's accumulators merged, on every rank (exact: the same bits whatever the split).
  void sum(std::span<ExactSum> sums) const;
  // The largest value over the ranks, on every rank.
  double max(double v) const;
  // True on every rank if it is true on any.
  bool any(bool v) const;
  // Waits for every rank.
  void barrier() const;

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;  // this Comm called MPI_Init (and so calls MPI_Finalize)
  bool active_ = false;       // MPI is initialised: the collectives below talk to the peers
};

}  // namespace gouge::parallel
