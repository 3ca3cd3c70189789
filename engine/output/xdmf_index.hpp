// SPDX-License-Identifier: GPL-3.0-or-later
// The XDMF index beside a results file (OUT.xdmf) that ParaView opens: one grid per mesh
// snapshot, its data read from the HDF5 file. Internal to engine/output (used by h5_output.cpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gouge::xdmf {

// One mesh snapshot of the results file: group /snapshots/<name>.
struct Snapshot {
  std::string name;
  double time = 0;  // s
  std::int64_t step = 0;
};

// The index text: a temporal collection of `snapshots` over the results file's /mesh of
// `nodes` nodes and `elements` triangles; datasets are named "h5_name:/path".
std::string text(const std::string& h5_name, std::size_t nodes, std::size_t elements,
                 const std::vector<Snapshot>& snapshots);

// Writes text() to `xdmf_path` + ".tmp" and renames it over `xdmf_path`, so the index is never
// torn. Throws std::runtime_error if it cannot be written or renamed.
void write(const std::string& xdmf_path, const std::string& h5_name, std::size_t nodes,
           std::size_t elements, const std::vector<Snapshot>& snapshots);

}  // namespace gouge::xdmf
