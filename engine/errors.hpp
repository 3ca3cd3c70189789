// SPDX-License-Identifier: GPL-3.0-or-later
// Error types the CLI maps to exit codes: InputError -> 2 (bad input), NumericalError -> 3.
#pragma once
#include <stdexcept>
#include <string>

namespace gouge {

// A scene, mesh or command-line value the engine cannot accept. The message names the file,
// the key (and line where known) and the allowed values.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The simulation became invalid (non-finite state, inverted element). The message names the
// step and the element, node or body at fault.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNumerical = 3;

}  // namespace gouge
