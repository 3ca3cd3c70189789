// SPDX-License-Identifier: GPL-3.0-or-later
// What a launcher tells a process through its environment: an MPI launcher (Open MPI's mpirun,
// a PMI or PMIx launcher) or a Slurm job step (`srun -n N`, which sets SLURM_STEP_NUM_TASKS and
// SLURM_PROCID whether or not it speaks PMI; a batch script's own shell has no step and so
// counts as one process). Shared by both builds of engine/parallel/comm.hpp.
#pragma once
#include <cstdlib>
#include <string>

namespace gouge::parallel {

struct LaunchEnv {
  int rank = 0, size = 1;  // size 1 when nothing says otherwise
  bool mpi = false;        // an MPI launcher's variables are set: MPI_Init will find its peers
};

inline LaunchEnv launch_env() {
  auto number = [](const char* name, int& out) {
    const char* v = std::getenv(name);
    if (v == nullptr || *v == '\0') return false;
    try {
      out = std::stoi(v);
    } catch (...) {
      return false;
    }
    return true;
  };
  LaunchEnv e;
  int size = 0, rank = 0;
  if (number("OMPI_COMM_WORLD_SIZE", size) || number("PMI_SIZE", size) || number("PMIX_SIZE", size)) {
    e.mpi = true;
    if (number("OMPI_COMM_WORLD_RANK", rank) || number("PMI_RANK", rank) || number("PMIX_RANK", rank))
      e.rank = rank;
  } else if (number("PMIX_RANK", rank)) {
    e.mpi = true;  // a PMIx launch that does not say its size (MPI_Init will)
    e.rank = rank;
  }
  if (size < 1) {  // no size from MPI's variables: a Slurm step's, if any
    int n = 0, id = 0;
    if (number("SLURM_STEP_NUM_TASKS", n) && n > 0) {
      size = n;
      if (!e.mpi && number("SLURM_PROCID", id)) e.rank = id;
    }
  }
  e.size = size > 0 ? size : 1;
  return e;
}

}  // namespace gouge::parallel
