// SPDX-License-Identifier: GPL-3.0-or-later
// Where checkpoints go: the default checkpoint beside a results file and the previous one kept.
#pragma once
#include <string>

namespace gouge {

// "out/run.h5" -> "out/run.checkpoint.h5".
std::string default_checkpoint_path(const std::string& results_path);
// "out/run.checkpoint.h5" -> "out/run.checkpoint.prev.h5": where a write moves the old one.
std::string previous_checkpoint_path(const std::string& path);

}  // namespace gouge
