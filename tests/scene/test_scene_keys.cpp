// SPDX-License-Identifier: GPL-3.0-or-later
// The scene key tables: scenarios/README.md shows them as they are; unknown-key messages list them.
#include <doctest/doctest.h>

#include <string>

#include "engine/errors.hpp"
#include "engine/scene/key_docs.hpp"
#include "engine/scene/scene_spec.hpp"
#include "tests/support.hpp"

using namespace gouge;

TEST_SUITE("scene") {
  TEST_CASE("scenarios/README.md's key tables are generated from the key tables") {
    const std::string readme = test::slurp(std::string(GOUGE_SOURCE_DIR) + "/scenarios/README.md");
    REQUIRE(!readme.empty());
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
    const std::string scene =
        std::string(GOUGE_SOURCE_DIR) + "/scenarios/verification/staged_block.toml";
    int checked = 0;
    for (const Section* s : kSections) {
      CAPTURE(s->label());
      std::string valid, message;
      for (const Key& k : s->keys) valid += (valid.empty() ? "" : ", ") + std::string(k.name);
      try {  // the first entry of an array: staged_block.toml has 5 of the 9 kinds
        parse_scene_file(scene, {std::string(s->name) + (s->array ? ".0" : "") + ".no_such=1"});
      } catch (const InputError& e) {
        message = e.what();
      }
      if (s->array && message.find("the scene has 0") != std::string::npos) continue;
      CHECK(message.ends_with("unknown key 'no_such' in " + s->label() + "; valid keys: " + valid));
      ++checked;
    }
    CHECK(checked == 13);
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
