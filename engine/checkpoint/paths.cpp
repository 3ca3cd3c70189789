// SPDX-License-Identifier: GPL-3.0-or-later
// Checkpoint file names derived from a results file or a checkpoint.
#include "engine/checkpoint/paths.hpp"

#include <filesystem>

namespace gouge {

namespace {

std::string with_stem_suffix(const std::string& path, const std::string& suffix) {
  const std::filesystem::path p(path);
  const std::string ext = p.has_extension() ? p.extension().string() : std::string(".h5");
  return (p.parent_path() / (p.stem().string() + suffix + ext)).string();
}

}  // namespace

std::string default_checkpoint_path(const std::string& results_path) {
  return with_stem_suffix(results_path, ".checkpoint");
}

std::string previous_checkpoint_path(const std::string& path) {
  return with_stem_suffix(path, ".prev");
}

}  // namespace gouge
