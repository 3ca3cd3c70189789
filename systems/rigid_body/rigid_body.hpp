// Rigid bodies (kind = "rigid"): RigidForce sums the force channels on each rigid body's nodes
// into a force and a torque about its centre of mass (rigid.wrench); RigidMotion integrates the
// body's translation and rotation with central differences and sets its nodes' positions and
// velocities from that rigid motion, so contact, sensors and output see them. Rigid bodies have
// no internal force; their triangles still take part in contact.
#pragma once
#include <vector>

#include "components/world.hpp"
#include "systems/system.hpp"

namespace gouge {

// Fills world.rigid from the bodies of kind rigid (mass, inertia and centre of mass from the
// lumped nodal masses; initial v and omega fitted to the nodes' initial velocities, which the
// builder sets as a rigid motion). Call once after the scene is built.
void init_rigid_bodies(World& world);

class RigidForce final : public System {
 public:
  // `channels`: the force channels present in the scene (internal is ignored: rigid bodies
  // have none).
  RigidForce(World& world, std::vector<ForceChannel> channels);
  std::string_view name() const override { return "rigid_force"; }
  Access access() const override;
  void run(const StepContext& ctx) override;

 private:
  World& world_;
  std::vector<ForceChannel> channels_;
};

class RigidMotion final : public System {
 public:
  // track_work: accumulate the work of loads on rigid nodes in node.work (energy bookkeeping).
  RigidMotion(World& world, bool track_work);
  std::string_view name() const override { return "rigid_motion"; }
  Access access() const override;
  void run(const StepContext& ctx) override;

 private:
  World& world_;
  bool track_work_;
};

// Synchronised velocity v_n = v_{n-1/2} + dt/2 a_n of the point (px, py) of rigid row r at
// step n, from the wrench of step n (run after RigidForce, before RigidMotion).
void rigid_point_velocity(const RigidStore& rigid, std::size_t r, double px, double py, double dt,
                          double& vx, double& vy);

// Leapfrog kinetic energy 1/2 m v_{n-1/2} . v_{n+1/2} + 1/2 I omega_{n-1/2} omega_{n+1/2} of all
// rigid bodies at step n (after RigidForce), J/m.
double rigid_kinetic_energy(const RigidStore& rigid, double dt);

}  // namespace gouge
