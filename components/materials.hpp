// SPDX-License-Identifier: GPL-3.0-or-later
// Material table: elastic constants, density and damping per material, in SI units.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "components/ids.hpp"

namespace gouge {

// Plane strain keeps the 3D Lame lambda; plane stress uses lambda* = 2 mu lambda / (lambda + 2 mu)
// (docs/physics.md section 1).
enum class PlaneMode { Strain, Stress };

struct Material {
  std::string name;
  double density = 0.0;        // kg/m^3
  double young = 0.0;          // Pa
  double poisson = 0.0;        // -
  double damping_ratio = 0.0;  // xi, eta = 2 h xi sqrt(E rho)

  double shear_modulus() const { return young / (2.0 * (1.0 + poisson)); }
  double lame_lambda_3d() const {
    return young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
  }
  // The lambda the 2D law uses in the given mode.
  double lame_lambda(PlaneMode mode) const {
    const double l = lame_lambda_3d();
    const double m = shear_modulus();
    return mode == PlaneMode::Strain ? l : 2.0 * m * l / (l + 2.0 * m);
  }
  // P-wave speed of the 2D continuum, m/s: sqrt((lambda + 2 mu) / rho).
  double p_wave_speed(PlaneMode mode) const {
    return std::sqrt((lame_lambda(mode) + 2.0 * shear_modulus()) / density);
  }
};

struct MaterialTable {
  std::vector<Material> items;
  const Material& operator[](MaterialId id) const { return items[id.index()]; }
  std::size_t size() const { return items.size(); }
  MaterialId find(const std::string& name) const {
    for (std::size_t i = 0; i < items.size(); ++i)
      if (items[i].name == name) return MaterialId(i);
    return MaterialId{};
  }
};

}  // namespace gouge
