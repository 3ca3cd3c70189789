// SPDX-License-Identifier: GPL-3.0-or-later
// What an MPI launcher (Open MPI's mpirun, a PMI or PMIx launcher such as srun) tells a process
// through its environment: shared by both builds of engine/parallel/comm.hpp.
#pragma once
#include <cstdlib>
#include <string>

namespace gouge::parallel {

// The rank and size an MPI launcher gave this process, or 0 and 1 (launched false).
struct LaunchEnv {
  int rank = 0, size = 1;
  bool launched = false;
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
  int size = 1, rank = 0;
  if (number("OMPI_COMM_WORLD_SIZE", size) || number("PMI_SIZE", size) || number("PMIX_SIZE", size)) {
    e.launched = true;
    e.size = size > 0 ? size : 1;
    if (number("OMPI_COMM_WORLD_RANK", rank) || number("PMI_RANK", rank) || number("PMIX_RANK", rank))
      e.rank = rank;
  } else if (std::getenv("PMIX_RANK") != nullptr) {
    e.launched = true;  // a PMIx launch that did not say its size: MPI will
    number("PMIX_RANK", e.rank);
  }
  return e;
}

}  // namespace gouge::parallel
