// SPDX-License-Identifier: GPL-3.0-or-later
// The house rules of docs/architecture.md, checked on the source tree: the layers include only
// downwards (components <- physics <- systems <- engine), no system includes another, the scene
// builder's header includes no system, no source file runs past about 600 lines without saying
// why at its top, every source file carries its SPDX license line, and every citation of the
// physics document points at docs/physics.md.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = GOUGE_SOURCE_DIR;

std::vector<fs::path> sources(const std::vector<std::string>& folders,
                              const std::vector<std::string>& exts = {".cpp", ".hpp", ".py"}) {
  std::vector<fs::path> out;
  for (const auto& f : folders)
    for (const auto& e : fs::recursive_directory_iterator(kRoot / f)) {
      const auto ext = e.path().extension().string();
      if (e.is_regular_file() && std::find(exts.begin(), exts.end(), ext) != exts.end()) out.push_back(e.path());
    }
  return out;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The project headers a file includes ("a/b/c.hpp").
std::vector<std::string> includes(const fs::path& p) {
  static const std::regex inc(R"re(^\s*#\s*include\s+"([^"]+)")re");
  std::vector<std::string> out;
  std::smatch m;
  for (const auto& line : lines_of(p))
    if (std::regex_search(line, m, inc)) out.push_back(m[1]);
  return out;
}

std::string rel_path(const fs::path& p) { return fs::relative(p, kRoot).generic_string(); }

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

TEST_SUITE("engine") {
  TEST_CASE("layers include downwards only from the engine to systems to physics to components") {
    for (const auto& p : sources({"components"}))
      for (const auto& inc : includes(p)) {
        INFO(rel_path(p), " includes ", inc);
        CHECK_FALSE((starts_with(inc, "physics/") || starts_with(inc, "systems/") || starts_with(inc, "engine/")));
      }
    for (const auto& p : sources({"physics"}))
      for (const auto& inc : includes(p)) {
        INFO(rel_path(p), " includes ", inc);
        CHECK_FALSE((starts_with(inc, "systems/") || starts_with(inc, "engine/")));
      }
    for (const auto& p : sources({"systems"}))
      for (const auto& inc : includes(p)) {
        INFO(rel_path(p), " includes ", inc);
        CHECK_FALSE(starts_with(inc, "engine/"));
      }
  }

  TEST_CASE("no system includes another system's folder") {
    int seen = 0;
    for (const auto& p : sources({"systems"})) {
      const std::string rel = rel_path(p);  // systems/X/file or systems/file
      const auto slash = rel.find('/', 8);
      if (slash == std::string::npos) continue;  // systems/system.hpp, the interface
      const std::string own = rel.substr(0, slash + 1);
      ++seen;
      for (const auto& inc : includes(p)) {
        INFO(rel, " includes ", inc);
        CHECK_FALSE((starts_with(inc, "systems/") && inc != "systems/system.hpp" && !starts_with(inc, own)));
      }
    }
    CHECK(seen >= 10);
  }

  TEST_CASE("the scene builder's header includes no system") {
    for (const auto& inc : includes(kRoot / "engine/scene/scene_builder.hpp")) {
      INFO(inc);
      CHECK_FALSE(starts_with(inc, "systems/"));
    }
  }

  TEST_CASE("no source file is over 600 lines without a reason at its top") {
    for (const auto& p : sources({"components", "physics", "systems", "engine", "tests", "tools"})) {
      const auto lines = lines_of(p);
      if (lines.size() <= 600) continue;
      bool reason = false;
      for (std::size_t k = 0; k < std::min<std::size_t>(12, lines.size()); ++k)
        reason = reason || lines[k].find("over 600 lines") != std::string::npos;
      INFO(rel_path(p), ": ", lines.size(), " lines and no 'over 600 lines' reason in its first 12");
      CHECK(reason);
    }
  }

  TEST_CASE("every source file names its license in an SPDX line near its top") {
    auto files = sources({"components", "physics", "systems", "engine", "tests", "tools"});
    files.push_back(kRoot / "CMakeLists.txt");
    for (const auto& p : files) {
      if (starts_with(rel_path(p), "tests/data/")) continue;
      const auto lines = lines_of(p);
      bool tagged = false;
      for (std::size_t k = 0; k < std::min<std::size_t>(3, lines.size()); ++k)
        tagged = tagged || lines[k].find("SPDX-License-Identifier: GPL-3.0-or-later") != std::string::npos;
      INFO(rel_path(p));
      CHECK(tagged);
    }
  }

  TEST_CASE("every citation of the physics document points at docs/physics.md and it exists") {
    REQUIRE(fs::exists(kRoot / "docs/physics.md"));
    REQUIRE(fs::exists(kRoot / "docs/architecture.md"));
    REQUIRE(fs::exists(kRoot / "LICENSE"));
    const std::regex bare(R"((^|[^/A-Za-z_])PHYSICS\.md)");
    auto files = sources({"components", "physics", "systems", "engine", "tests", "tools", "scenarios", "docs"},
                         {".cpp", ".hpp", ".py", ".toml", ".md", ".csv"});
    files.push_back(kRoot / "README.md");
    for (const auto& p : files) {
      if (rel_path(p) == "docs/physics.md") continue;  // it names the design map it replaces
      int n = 0;
      for (const auto& line : lines_of(p)) {
        ++n;
        INFO(rel_path(p), ":", n, ": ", line);
        CHECK_FALSE(std::regex_search(line, bare));
      }
    }
  }
}
