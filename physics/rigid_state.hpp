// SPDX-License-Identifier: GPL-3.0-or-later
// Rigid bodies at the level of the store: setting up world.rigid, the synchronised velocity of a
// point, the leapfrog kinetic energy.
#pragma once
#include <cstddef>

#include "components/world.hpp"
#include "physics/exact_sum.hpp"

namespace gouge {

// Fills world.rigid from the bodies of kind rigid (mass, inertia and centre of mass from the
// lumped nodal masses; initial v and omega fitted to the nodes' initial velocities, which the
// builder sets as a rigid motion). Call once after the scene is built.
void init_rigid_bodies(World& world);

// Synchronised velocity v_n = v_{n-1/2} + dt/2 a_n of the point (px, py) of rigid row r at
// step n, from the wrench of step n (run after RigidForce, before RigidMotion).
void rigid_point_velocity(const RigidStore& rigid, std::size_t r, double px, double py, double dt,
                          double& vx, double& vy);

// Leapfrog kinetic energy 1/2 m v_{n-1/2} . v_{n+1/2} + 1/2 I omega_{n-1/2} omega_{n+1/2} of all
// rigid bodies at step n (after RigidForce), J/m, added term by term to `ke`.
void add_rigid_kinetic_energy(const RigidStore& rigid, double dt, ExactSum& ke);

}  // namespace gouge
