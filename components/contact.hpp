// SPDX-License-Identifier: GPL-3.0-or-later
// Contact data: the material-pair law table, the persistent list of candidate triangle pairs
// with their friction state and element-local force slots, and the interface accounting.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "components/ids.hpp"
#include "components/stores.hpp"

namespace gouge {

// Penalty (Pa), Coulomb coefficient and tangential stiffness per unit contact length (Pa/m) per
// material pair, symmetric; a NaN penalty means "no law" (the builder refuses scenes where such
// a pair can touch).
struct ContactLawTable {
  std::size_t materials = 0;
  std::vector<double> penalty, mu, tangential_stiffness;  // [a * materials + b]
  std::size_t index(MaterialId a, MaterialId b) const { return a.index() * materials + b.index(); }
  void resize(std::size_t n) {
    materials = n;
    const double none = std::numeric_limits<double>::quiet_NaN();
    penalty.assign(n * n, none);
    mu.assign(n * n, 0.0);
    tangential_stiffness.assign(n * n, none);
  }
  bool any_friction() const {
    for (std::size_t i = 0; i < mu.size(); ++i)
      if (mu[i] > 0 && tangential_stiffness[i] > 0) return true;
    return false;
  }
};

// A named pair of body groups whose mutual contact force is summed every step: force on the
// bodies of group_b exerted by those of group_a (the reaction on group_a is its negative).
struct Interface {
  std::string name, group_a, group_b;
};

using FrictionState = std::array<double, 24>;

// Candidate pairs (element a < element b, different bodies), sorted by (a, b) after each
// detection. The contact systems own all of it; slots are 6 per pair: nodes of a then of b.
struct ContactPairs {
  std::vector<std::int32_t> a, b;
  // Friction state per pair (physics/contact_potential.hpp, PairState): [0..5] the mean slip of
  // each contactor edge, m, [6..11] the length of its overlap at the last step, m, [12..23] the
  // friction forces of the last step on the nodes of a then b (x, y), N/m.
  std::vector<FrictionState> slip;
  std::vector<std::int32_t> law;            // index into ContactLawTable
  std::vector<std::int16_t> interface;      // interface index, -1 none
  std::vector<std::int8_t> b_side;          // 1: element b is in the interface's group_b
  std::vector<double> slot_fx, slot_fy;     // [6 p + k]
  NodeElementAdjacency node_slots;          // node -> pair slots (CSR, ascending slot order)
  std::size_t size() const { return a.size(); }
};

// Contact bookkeeping of the run (deterministic sums, J/m and counts).
struct ContactState {
  double buffer = 0;                 // detection buffer, m (scene value)
  double margin = 0;                 // margin of the last detection: max(buffer, 4 v_max dt)
  double detection_speed = 0;        // largest node speed at the last detection, m/s
  bool keeps_slip = false;           // pairs carry friction state (ContactSearch sets it)
  std::vector<double> ref_x, ref_y;  // node positions at the last detection
  Step detections = 0;
  Step late_detections = 0;          // pairs found already overlapping (a missed contact)
  Step last_detection_step = -1;
  // Diagnostics of this process (not checkpointed): pair-steps the contact pass saw, skipped as
  // still apart, and sent to the kernel (the rest were settled apart by the separation test).
  Step pair_steps = 0;
  Step skipped_pairs = 0;
  Step kernel_pairs = 0;
  double friction_dissipated = 0;    // accumulated frictional work, J/m
  std::vector<std::array<double, 2>> interface_force;  // per interface, this step, N/m
};

}  // namespace gouge
