// SPDX-License-Identifier: GPL-3.0-or-later
// Comm over one process: the build without MPI (GOUGE_MPI off or Open MPI not found).
#include "engine/parallel/comm.hpp"

#include "engine/parallel/launch_env.hpp"

namespace gouge::parallel {

bool built_with_mpi() { return false; }

Comm::Comm(int&, char**&) {
  const LaunchEnv env = launch_env();
  rank_ = env.rank;
  size_ = env.size;
}
Comm::~Comm() = default;
void Comm::sum(std::span<ExactSum>) const {}
double Comm::max(double v) const { return v; }
bool Comm::any(bool v) const { return v; }
void Comm::barrier() const {}

}  // namespace gouge::parallel
