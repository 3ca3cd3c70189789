// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target for the scene reader: any bytes either parse or throw InputError; anything
// else (a crash, a sanitizer report, another exception, a hang, unbounded memory) is a bug.
// Build and run: see tools/fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/errors.hpp"
#include "engine/scene/scene_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // "<fuzz>" is not a file, so relative mesh paths are not looked up on disk.
    (void)gouge::parse_scene_text(text, "<fuzz>");
  } catch (const gouge::InputError&) {
  }
  return 0;
}
