// SPDX-License-Identifier: GPL-3.0-or-later
// ContactSearch (structural): keeps the list of candidate triangle pairs between different
// bodies. Re-detects with the grid search only when the largest nodal displacement since the
// last detection exceeds half the buffer, so no contact is missed (docs/physics.md section 3); pairs
// persist between detections and keep their friction state across re-detection. The
// displacement check runs every `check_every` steps (the detection margin then covers that
// many steps at the speeds of the last detection). Triangles of two fixed bodies are never
// paired: fixed bodies share one search id, like the triangles of one body.
#pragma once
#include <vector>

#include "components/world.hpp"
#include "physics/grid_search.hpp"
#include "systems/system.hpp"

namespace gouge {

class ContactSearch final : public System {
 public:
  // friction_state: keep the pairs' slip column (only the frictional contact_force uses it).
  explicit ContactSearch(World& world, Step check_every = 1, bool friction_state = true);
  std::string_view name() const override { return "contact_search"; }
  Access access() const override;
  void run(const StepContext& ctx) override;
  Step every() const override { return check_every_; }
  // Runs a detection now (also used at construction for the initial pair list).
  void detect(Step step);
  std::size_t candidates() const { return candidates_.size(); }

 private:
  World& world_;
  Step check_every_ = 1;
  std::vector<std::int32_t> candidates_;  // contact-capable elements, ascending
  std::vector<std::int32_t> element_body_;
  SearchScratch scratch_;
  std::vector<CandidatePair> found_;
  ContactPairs next_;
};


}  // namespace gouge
