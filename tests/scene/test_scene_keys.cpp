// The scene key tables: scenarios/README.md shows them as they are; unknown-key messages list them.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/scene/key_docs.hpp"
#include "engine/scene/scene_spec.hpp"

using namespace gouge;

namespace {

const std::string kScene =
    std::string(GOUGE_SOURCE_DIR) + "/scenarios/verification/staged_block.toml";

// The message of the InputError the scene gives with `override`, or "" if it parses.
std::string error_with(const std::string& override_text) {
  try {
    parse_scene_file(kScene, {override_text});
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_SUITE("scene") {
  TEST_CASE("scenarios/README.md's key tables are generated from the key tables") {
    const std::string path = std::string(GOUGE_SOURCE_DIR) + "/scenarios/README.md";
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in);
    std::ostringstream text;
    text << in.rdbuf();
    const std::string readme = text.str();
    std::string generated;
    REQUIRE_NOTHROW(generated = with_key_tables(readme));
    INFO(
        "scenarios/README.md's key tables differ from engine/scene/scene_keys.hpp; regenerate "
        "them with `build/release/gouge keys --readme scenarios/README.md`");
    CHECK(generated == readme);
  }

  TEST_CASE("a text without one generated key table per section is refused") {
    CHECK_THROWS_AS(with_key_tables("# no tables\n"), InputError);
    const std::string all = keys_markdown();
    CHECK(with_key_tables(all) == all);
    CHECK_THROWS_AS(with_key_tables(all + all), InputError);
  }

  TEST_CASE("an unknown key's message lists its section's table") {
    int checked = 0;
    for (const Section* s : kSections) {
      CAPTURE(s->label());
      std::string valid;
      for (const Key& k : s->keys) valid += (valid.empty() ? "" : ", ") + std::string(k.name);
      const std::string message =
          error_with(std::string(s->name) + (s->array ? ".0" : "") + ".no_such_key=1");
      if (s->array && message.find("the scene has 0") != std::string::npos) continue;
      CHECK(message.ends_with("unknown key 'no_such_key' in " + s->label() +
                              "; valid keys: " + valid));
      ++checked;
    }
    CHECK(checked >= 13);  // the tables and the scene's five kinds of [[array]] entry
  }

  TEST_CASE("every key has a description and a kind's values") {
    for (const Section* s : kSections)
      for (const Key& k : s->keys) {
        CAPTURE(s->label());
        CAPTURE(k.name);
        CHECK(!k.about.empty());
        CHECK((k.type.kind == Kind::Choice) == !k.choices.empty());
      }
  }
}
