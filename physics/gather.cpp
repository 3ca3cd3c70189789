// SPDX-License-Identifier: GPL-3.0-or-later
// Gathering one contact pair's kernel input from the stores.
#include "physics/gather.hpp"

namespace gouge {

void load_pair(const World& w, std::size_t p, contact::PairInput& in) {
  const auto& el = w.elements;
  const auto& x = w.nodes.position;
  const auto& v = w.nodes.velocity;
  const auto ea = static_cast<std::size_t>(w.pairs.a[p]), eb = static_cast<std::size_t>(w.pairs.b[p]);
  for (int k = 0; k < 3; ++k) {
    const auto na = el.node[k][ea], nb = el.node[k][eb];
    in.a.p[k] = {x.x[na], x.y[na]};
    in.b.p[k] = {x.x[nb], x.y[nb]};
    in.va[k] = {v.x[na], v.y[na]};
    in.vb[k] = {v.x[nb], v.y[nb]};
  }
  in.edges_a = el.boundary[ea];
  in.edges_b = el.boundary[eb];
  const auto law = static_cast<std::size_t>(w.pairs.law[p]);
  in.penalty = w.contact_laws.penalty[law];
  in.mu = w.contact_laws.mu[law];
  in.tangential_stiffness = w.contact_laws.tangential_stiffness[law];
}

}  // namespace gouge
