// SPDX-License-Identifier: GPL-3.0-or-later
// The files a run reads and writes, checked before anything is opened for writing.
#pragma once
#include <string>
#include <vector>

#include "engine/scene/scene_spec.hpp"

namespace gouge {

// One file of a run: what it is ("scene file", "checkpoint file"), its path, and for an
// output the option that chooses it. Files of one family (the results file and its XDMF index;
// a checkpoint, its .prev and its .tmp) are named apart by construction and are not compared
// with each other.
struct RunFile {
  std::string what;
  std::string path;
  std::string option;  // outputs: "-o (or [output] file)", "--checkpoint (or [checkpoint] file)"
  int family = 0;      // outputs: 0 the results, 1 the checkpoints; inputs: 2 the checkpoint
                       // resumed from (which the run's own checkpoints may replace: it is read
                       // whole first), 3 any other
};

struct RunFiles {
  std::vector<RunFile> inputs;   // the scene file, its mesh files, the checkpoint resumed from
  std::vector<RunFile> outputs;  // the results file, its XDMF index and the index's .tmp;
                                 // the checkpoint, its .prev and .tmp
};

// The files of a run of `spec` writing `results` (none if empty) and checkpoints to
// `checkpoint` (none if empty), continued from the checkpoint `resume_from` (none if empty).
RunFiles run_files(const SceneSpec& spec, const std::string& results, const std::string& checkpoint,
                   const std::string& resume_from);

// Throws InputError, naming both paths, if an output is the same file as an input (device and
// inode where both exist, so hard and symbolic links count; else the same canonical path) or
// as an output of another family; and if an output's directory does not exist or is not
// writable, or an output exists and is not a regular file. The results file a resumed run
// continues is an output here: it is read too, by design.
void check_run_files(const RunFiles& files);

}  // namespace gouge
