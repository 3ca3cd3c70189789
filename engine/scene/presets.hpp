// SPDX-License-Identifier: GPL-3.0-or-later
// Accuracy presets (`[numerics] preset`): the knobs of docs/accuracy-cost.md set together, with
// what each measured on the reduced fault model. Header-only: the scene parser (and the fuzz
// target built from it alone) and `gouge check` read the same table.
#pragma once
#include <array>
#include <string_view>

namespace gouge {

struct NumericsPreset {
  std::string_view name;
  // The knobs it sets, each only where the scene (or --set) does not; 0 or "" leaves a knob
  // alone. run.dt_safety; run.dt (s) with run.allow_unstable_dt (both skipped when the scene
  // gives run.dt); in a [fault] scene fault.particle_element and fault.plate_element_teeth (m)
  // and fault.particle_mesh.
  double dt_safety = 0;
  double dt = 0;
  bool allow_unstable_dt = false;
  double particle_element = 0;
  double plate_element_teeth = 0;
  std::string_view particle_mesh = "";
  // Measured by `tools/accuracy_cost --study fault --presets` (docs/accuracy-cost/fault.csv):
  // the demo scene cut to 26 ms on one thread; wall time relative to "standard", and errors
  // from 3 to 16 ms after shearing begins against the fine reference run (particle and tooth
  // elements 0.3 mm, dt_safety 0.5): mean mu (absolute), stick-phase dVs (over V) and the
  // Kolmogorov-Smirnov distance between the couple-strength distributions. Two runs 1 % apart
  // in dt differ by 0.035, 0.096 and 0.62 (chaos): below that, the errors do not rank.
  // Re-measured on commit d4f3ab1 (issue 16: per-node step, even meshes, deposited packing).
  double cost_ratio = 0;  // measured wall time / the standard run's (about +-30 %: shared machine)
  double work_ratio = 0;  // element-steps / the standard run's (exact; what the wall time follows)
  double error_mu = 0;
  double error_dvs_over_v = 0;
  double ks_vc = 0;
};

inline constexpr std::array<NumericsPreset, 4> kNumericsPresets = {{
    {.name = "draft", .dt_safety = 0.9, .particle_element = 0.5e-3, .plate_element_teeth = 0.6e-3,
     .cost_ratio = 0.50, .work_ratio = 0.55, .error_mu = 0.013, .error_dvs_over_v = 0.057, .ks_vc = 0.552},
    {.name = "standard", .dt_safety = 0.8, .particle_element = 0.4e-3, .plate_element_teeth = 0.4e-3,
     .cost_ratio = 1.0, .work_ratio = 1.0, .error_mu = 0.019, .error_dvs_over_v = 0.054, .ks_vc = 0.343},
    // It is the reference run.
    {.name = "reference", .dt_safety = 0.5, .particle_element = 0.3e-3, .plate_element_teeth = 0.3e-3,
     .cost_ratio = 2.49, .work_ratio = 3.23},
    // The paper's Table 1 step, 1e-4 ms, for the paper's stiffnesses (scenarios/fault/paper.toml):
    // fan particles (a centre node and one triangle per 0.3 mm boundary edge, 13 and 17) and
    // 0.8 mm tooth elements raise the per-node contact limit from 2.58e-8 s to 8.23e-8 s; the
    // paper's step is 1.22 x that estimate (1.03 x before its 0.85 margin), inside the measured
    // stable range of fan particles (stable at 1.5 x, failing at 2.5 x: particle_stack.toml,
    // tests/stability/test_node_contact_step.cpp), hence run.allow_unstable_dt; the guards stay on.
    {.name = "paper", .dt = 1e-7, .allow_unstable_dt = true, .plate_element_teeth = 0.8e-3,
     .particle_mesh = "fan", .cost_ratio = 0.49, .work_ratio = 0.47, .error_mu = 0.098,
     .error_dvs_over_v = 0.094, .ks_vc = 0.471},
}};

// The preset of that name, or nullptr.
inline const NumericsPreset* find_numerics_preset(std::string_view name) {
  for (const NumericsPreset& p : kNumericsPresets)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace gouge
