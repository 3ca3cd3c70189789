// SPDX-License-Identifier: GPL-3.0-or-later
// The bad-input corpus: every tests/data/bad_scenes/*.toml names the message substring it expects
// on its first line ("# expect: ..."). Files starting with '9' are engine-level: they must parse.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/scene/scene_spec.hpp"

namespace fs = std::filesystem;

TEST_SUITE("scene") {
  TEST_CASE("bad scenes fail with the expected message") {
    const fs::path dir = fs::path(GOUGE_SOURCE_DIR) / "tests" / "data" / "bad_scenes";
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".toml") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    CHECK(files.size() >= 20);
    for (const fs::path& file : files) {
      const std::string name = file.filename().string();
      CAPTURE(name);
      std::ifstream in(file);
      std::string first;
      std::getline(in, first);
      const std::string prefix = "# expect: ";
      REQUIRE(first.rfind(prefix, 0) == 0);
      const std::string expected = first.substr(prefix.size());
      REQUIRE(!expected.empty());
      if (name.front() == '9') {
        CHECK_NOTHROW(gouge::parse_scene_file(file.string()));
        continue;
      }
      std::string message;
      try {
        gouge::parse_scene_file(file.string());
      } catch (const gouge::InputError& e) {
        message = e.what();
      }
      CAPTURE(message);
      CHECK_MESSAGE(!message.empty(), "no InputError");
      CHECK(message.find(expected) != std::string::npos);
      CHECK(message.find(name) != std::string::npos);
    }
  }
}
