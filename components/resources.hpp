// SPDX-License-Identifier: GPL-3.0-or-later
// The catalogue of step-graph resources: one name per column group that a system may declare
// it reads or writes (System::access). The step graph derives its edges from these names and
// refuses any name that is not here (engine/step_graph.cpp), so a misspelt name is an error
// naming the system, never a silently missing edge. The immutable ones are inputs that no
// system writes during a step (the mesh, the tables): declaring them documents the read and
// adds no edge; the run loop changes the stage tables only between steps.
#pragma once
#include <string_view>

namespace gouge::res {

// Node columns.
inline constexpr char node_position[] = "node.position";
inline constexpr char node_velocity[] = "node.velocity";
inline constexpr char node_mass[] = "node.mass";
inline constexpr char node_reference[] = "node.reference";
inline constexpr char node_force_internal[] = "node.force_internal";
inline constexpr char node_force_external[] = "node.force_external";
inline constexpr char node_force_contact[] = "node.force_contact";
inline constexpr char node_work[] = "node.work";
inline constexpr char node_adjacency[] = "node.adjacency";
// Element columns.
inline constexpr char element_topology[] = "element.topology";
inline constexpr char element_reference[] = "element.reference";
inline constexpr char element_boundary[] = "element.boundary";
inline constexpr char element_force_slots[] = "element.force_slots";
inline constexpr char element_dissipated[] = "element.dissipated";
// Contact pairs and their sums.
inline constexpr char contact_pairs[] = "contact.pairs";
inline constexpr char contact_slots[] = "contact.slots";
inline constexpr char contact_totals[] = "contact.totals";
inline constexpr char contact_slip[] = "contact.slip";
inline constexpr char contact_laws[] = "contact.laws";
inline constexpr char contact_search[] = "contact.search";
// Rigid bodies.
inline constexpr char rigid_state[] = "rigid.state";
inline constexpr char rigid_wrench[] = "rigid.wrench";
// Tables fixed at build or changed by the stage machine between steps.
inline constexpr char material_table[] = "material.table";
inline constexpr char load_table[] = "load.table";
inline constexpr char constraint_table[] = "constraint.table";
// Outputs of the sampling and checking systems.
inline constexpr char energy_totals[] = "energy.totals";
inline constexpr char probe_samples[] = "probe.samples";
inline constexpr char sensor_samples[] = "sensor.samples";
inline constexpr char guard_state[] = "guard.state";

struct Resource {
  std::string_view name;
  bool immutable;  // no system writes it during a step
  std::string_view what;
};

inline constexpr Resource kCatalogue[] = {
    {node_position, false, "current node positions (NodeStore::position)"},
    {node_velocity, false, "node velocities v_{n-1/2} -> v_{n+1/2}"},
    {node_mass, true, "lumped masses and their inverses"},
    {node_reference, true, "reference (undeformed) node positions"},
    {node_force_internal, false, "the internal-force channel"},
    {node_force_external, false, "the external-force channel (gravity, tractions, drag)"},
    {node_force_contact, false, "the contact-force channel"},
    {node_work, false, "external work per node"},
    {node_adjacency, true, "node -> element-slot CSR of the deformable triangles"},
    {element_topology, true, "element node ids, body and material ids"},
    {element_reference, true, "F0^-1, reference area, mu, lambda, eta per element"},
    {element_boundary, true, "boundary-edge masks"},
    {element_force_slots, false, "per-element nodal force slots"},
    {element_dissipated, false, "viscous dissipation per element"},
    {contact_pairs, false, "the contact pair list (a, b, law, interface)"},
    {contact_slots, false, "per-pair nodal force slots and their node CSR"},
    {contact_totals, false, "friction dissipation and interface forces"},
    {contact_slip, false, "the tangential spring (slip) state per pair"},
    {contact_laws, true, "the contact law table (penalty, friction, tangential penalty)"},
    {contact_search, false, "the search margin, detection speed and detection counts"},
    {rigid_state, false, "rigid-body position, angle and velocities"},
    {rigid_wrench, false, "rigid-body force and torque"},
    {material_table, true, "materials (density, elastic constants)"},
    {load_table, true, "gravity, tractions and stage drag (changed between steps only)"},
    {constraint_table, true, "prescribed velocities (started between steps only)"},
    {energy_totals, false, "the energy balance terms"},
    {probe_samples, false, "probe values"},
    {sensor_samples, false, "sensor values"},
    {guard_state, false, "what the guards found"},
};

// The catalogue entry of a name, or nullptr.
constexpr const Resource* find(std::string_view name) {
  for (const auto& r : kCatalogue)
    if (r.name == name) return &r;
  return nullptr;
}

}  // namespace gouge::res
