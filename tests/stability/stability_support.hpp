// SPDX-License-Identifier: GPL-3.0-or-later
// Shared helpers of the stability suite: step a simulation while tracking the worst energy
// balance error, and scan a results file for non-finite values.
#pragma once
#include <hdf5.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "tests/support.hpp"

namespace gouge::test {

// What a stepped run saw.
struct RunStats {
  Step steps = 0;
  double worst_balance = 0;  // largest balance_error() over the energy samples
  double final_balance = 0;
  double worst_penetration = 0;  // world.guard.worst_penetration at the end
  Step late = 0;
  std::string failure;  // NumericalError message, empty if none
};

// Steps `sim` n times (or its planned steps), calling `each(n)` after every step.
template <class Each>
RunStats step_run(Simulation& sim, Step n, Each&& each) {
  RunStats r;
  World& w = sim.world();
  try {
    for (Step k = 0; k < n; ++k) {
      sim.step();
      ++r.steps;
      if (w.energy.sampled_step == k) r.worst_balance = std::fmax(r.worst_balance, sim.balance_error());
      each(k);
    }
  } catch (const NumericalError& e) {
    r.failure = e.what();
  }
  r.final_balance = sim.balance_error();
  r.worst_penetration = w.guard.worst_penetration;
  r.late = w.contact.late_detections;
  return r;
}

inline RunStats step_run(Simulation& sim, Step n) {
  return step_run(sim, n, [](Step) {});
}

// Number of non-finite values in every floating-point dataset of an HDF5 file, and how many
// datasets were read (-1 if the file cannot be opened).
struct NanScan {
  long datasets = -1;
  long non_finite = 0;
  std::string first_bad;
};

inline NanScan scan_non_finite(const std::string& path) {
  NanScan s;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return s;
  s.datasets = 0;
  auto visit = [](hid_t obj, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    auto* scan = static_cast<NanScan*>(data);
    if (info->type != H5O_TYPE_DATASET) return 0;
    const hid_t d = H5Dopen2(obj, name, H5P_DEFAULT);
    const hid_t type = H5Dget_type(d);
    if (H5Tget_class(type) == H5T_FLOAT) {
      const hid_t space = H5Dget_space(d);
      std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
      if (!v.empty()) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      ++scan->datasets;
      for (double x : v)
        if (!std::isfinite(x)) {
          if (scan->non_finite++ == 0) scan->first_bad = name;
        }
      H5Sclose(space);
    }
    H5Tclose(type);
    H5Dclose(d);
    return 0;
  };
  H5Ovisit(file, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &s);
  H5Fclose(file);
  return s;
}

}  // namespace gouge::test
