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
  // The knobs it sets, each only where the scene (or --set) does not: run.dt_safety, and in a
  // [fault] scene fault.particle_element and fault.plate_element_teeth (m).
  double dt_safety;
  double particle_element;
  double plate_element_teeth;
  // Measured by `tools/accuracy_cost --study fault --presets` (docs/accuracy-cost/fault.csv):
  // the demo scene cut to 26 ms on one thread; wall time relative to "standard", and errors
  // from 3 to 16 ms after shearing begins against the fine reference run (particle and tooth
  // elements 0.3 mm, dt_safety 0.5): mean mu (absolute), stick-phase dVs (over V) and the
  // Kolmogorov-Smirnov distance between the couple-strength distributions. Two runs 1 % apart
  // in dt differ by 0.048, 0.21 and 0.55 (chaos): below that, the errors do not rank.
  double cost_ratio;  // measured wall time / the standard run's (about +-30 %: shared machine)
  double work_ratio;  // element-steps / the standard run's (exact; what the wall time follows)
  double error_mu;
  double error_dvs_over_v;
  double ks_vc;
};

inline constexpr std::array<NumericsPreset, 3> kNumericsPresets = {{
    {"draft", 0.9, 0.5e-3, 0.6e-3, 0.49, 0.40, 0.112, 0.112, 0.425},
    {"standard", 0.8, 0.4e-3, 0.4e-3, 1.0, 1.0, 0.088, 0.045, 0.367},
    {"reference", 0.5, 0.3e-3, 0.3e-3, 2.40, 3.15, 0.0, 0.0, 0.0},  // it is the reference run
}};

// The preset of that name, or nullptr.
inline const NumericsPreset* find_numerics_preset(std::string_view name) {
  for (const NumericsPreset& p : kNumericsPresets)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace gouge
