// SPDX-License-Identifier: GPL-3.0-or-later
// Checked checkpoints (issue 17): a checkpoint whose bytes were flipped (in its seal, in the
// HDF5 superblock, in dataset data), cut, appended to or emptied, an older format without the
// seal, a state a checksum cannot vouch for (NaN, infinities, a negative margin, a column of
// the wrong length: edited and resealed), and a path that is a directory, a device or a link
// to one are each refused with exit 2 naming the file and the problem, before anything is
// opened for writing: the results file, its XDMF index, the checkpoints and the scene keep
// their bytes and modification times. And gouge resume --allow-other-build.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "engine/checkpoint/checkpoint.hpp"
#include "engine/checkpoint/seal.hpp"
#include "engine/errors.hpp"
#include "tests/checkpoint/ckpt_edit.hpp"
#include "tests/checkpoint/h5_compare.hpp"
#include "tests/refusal.hpp"

using namespace gouge;
namespace fs = std::filesystem;

namespace {

const std::string kStaged = std::string(GOUGE_SOURCE_DIR) + "/scenarios/verification/staged_block.toml";

// A sandbox with a scene, a run of it stopped at step 300 (run.h5, its XDMF index, its
// checkpoint) and `ckpt`, the checkpoint's path.
struct Stopped {
  test::Sandbox s;
  fs::path scene, ckpt;
  explicit Stopped(const std::string& tag) : s(tag) {
    scene = s.dir.path / "block.toml";
    fs::copy_file(kStaged, scene);
    s.run_ok("run " + test::Sandbox::q(scene) + " -q --stop-after 300 -o " +
             test::Sandbox::q(s.dir.path / "run.h5"));
    ckpt = s.dir.path / "run.checkpoint.h5";
    REQUIRE(fs::exists(ckpt));
  }
  fs::path bad() const { return s.dir.path / "bad.h5"; }
  // gouge resume bad.h5 must be refused, naming bad.h5 and `words`.
  std::string refused(const std::vector<std::string>& words, const std::string& extra = "") {
    std::vector<std::string> all = words;
    all.push_back(bad().string());
    return test::expect_refused(s, "resume " + test::Sandbox::q(bad()) + extra, all);
  }
};

}  // namespace

TEST_SUITE("checkpoint") {
  TEST_CASE("xxh64 gives the published test vectors and the seal block is 512 bytes") {
    CHECK(xxh64("", 0) == 0xEF46DB3751D8E999ull);
    CHECK(xxh64("a", 1) == 0xD24EC4F1A98C6E5Bull);
    CHECK(xxh64("abc", 3) == 0x44BC2CF5AD770999ull);
    const std::string s = "Nobody inspects the spammish repetition";  // 39 bytes: the 32-byte path
    CHECK(xxh64(s.data(), s.size()) == 0xFBCEA83C8A378BF1ull);
    const std::string b = seal_block(12345, 0xabcdef);
    CHECK(b.size() == kSealBytes);
    CHECK(b.rfind(std::string(kSealMagic) + "\nbytes 12345\nxxh64 0000000000abcdef\n", 0) == 0);
  }

  TEST_CASE("a checkpoint with bytes flipped in its seal or superblock or data is refused and nothing changes") {
    Stopped r("ckpt_flip");
    const std::string bytes = test::slurp(r.ckpt);
    const std::size_t n = bytes.size();
    // The seal: its magic line, its length, its checksum, its zero padding.
    for (const std::size_t at : {std::size_t{0}, std::size_t{22}, std::size_t{40}, std::size_t{400}}) {
      CAPTURE(at);
      test::flip_byte(r.ckpt, r.bad(), at);
      r.refused({at == 0 ? "is not a gouge checkpoint" : "damaged header"});
    }
    // The HDF5 superblock (its signature, version, addresses) and the data of datasets.
    const std::size_t pos = test::dataset_offset(r.ckpt, "/state/node/position_x");
    const std::size_t vel = test::dataset_offset(r.ckpt, "/state/node/velocity_y");
    for (const std::size_t at : {kSealBytes, kSealBytes + 9, kSealBytes + 30, pos, pos + 7, vel + 13,
                                 n / 2, n - 1}) {
      CAPTURE(at);
      test::flip_byte(r.ckpt, r.bad(), at);
      r.refused({"is corrupt", "checksum"});
    }
    // The offset found is that of the stored values (the flips above hit the data).
    double x0 = 0;
    std::memcpy(&x0, bytes.data() + pos, sizeof x0);
    CHECK(x0 == test::read_doubles(r.ckpt, "/state/node/position_x")[0]);
  }

  TEST_CASE("a truncated or appended-to or empty checkpoint is refused and nothing changes") {
    Stopped r("ckpt_cut");
    const std::string bytes = test::slurp(r.ckpt);
    const std::size_t n = bytes.size();
    for (const std::size_t keep : {n - 1, n / 2, kSealBytes + 100, kSealBytes}) {
      CAPTURE(keep);
      test::write_bytes(r.bad(), bytes.substr(0, keep));
      r.refused({"is truncated", std::to_string(keep) + " bytes"});
    }
    test::write_bytes(r.bad(), bytes.substr(0, 300));
    r.refused({"is truncated", "300 bytes"});
    test::write_bytes(r.bad(), bytes + "x");
    r.refused({"1 bytes more than the " + std::to_string(n), "appended"});
    test::write_bytes(r.bad(), bytes + std::string(4096, '\0'));
    r.refused({"4096 bytes more"});
    test::write_bytes(r.bad(), "");
    r.refused({"is empty"});
    test::write_bytes(r.bad(), "[run]\nend_time = 1\n");
    r.refused({"is not a gouge checkpoint"});
  }

  TEST_CASE("an older checkpoint without the seal or a results file given as the checkpoint is refused saying the format changed") {
    Stopped r("ckpt_old");
    // Format 1 was this HDF5 file without the user block (HDF5 addresses do not count it).
    test::write_bytes(r.bad(), test::slurp(r.ckpt).substr(kSealBytes));
    r.refused({"older gouge", "format changed", "format 1"});
    fs::copy_file(r.s.dir.path / "run.h5", r.bad(), fs::copy_options::overwrite_existing);
    r.refused({"without the checksummed header", "results file"});
    // Another format line.
    std::string b = test::slurp(r.ckpt);
    b.replace(0, std::string(kSealMagic).size(), "gouge checkpoint 9");
    test::write_bytes(r.bad(), b);
    r.refused({"'gouge checkpoint 9'", "another checkpoint format"});
  }

  TEST_CASE("a resealed checkpoint with NaN or Inf in its state or a negative margin or a bad count is refused by validation") {
    Stopped r("ckpt_values");
    struct Edit {
      std::string dataset;
      std::size_t index;
      double value;
      std::vector<std::string> words;
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<Edit> edits = {
        {"/state/node/position_x", 3, nan, {"/state/node/position_x holds NaN at index 3"}},
        {"/state/node/position_y", 0, -inf, {"/state/node/position_y holds -inf"}},
        {"/state/node/velocity_y", 5, inf, {"/state/node/velocity_y holds +inf at index 5"}},
        {"/state/node/velocity_x", 1, nan, {"velocity_x holds NaN"}},
        {"/state/energy/kinetic", 0, nan, {"/state/energy/kinetic holds NaN"}},
        {"/state/constraint/start", 0, nan, {"/state/constraint/start holds NaN"}},
        {"/run/wall_seconds", 0, inf, {"/run/wall_seconds holds +inf"}},
        {"/state/contact/margin", 0, -1e-4, {"/state/contact/margin = -0.0001 is out of range"}},
        {"/state/contact/margin", 0, 0.0, {"/state/contact/margin = 0 is out of range", "contact.buffer"}},
        {"/state/contact/detection_speed", 0, -3.0, {"detection_speed = -3 is out of range"}},
        {"/state/guards/max_speed_seen", 0, -1.0, {"max_speed_seen = -1 is out of range"}},
        {"/run/stage_begin", 0, 1e9, {"/run/stage_begin[0] = 1000000000 is out of range"}},
        {"/run/system_seconds", 0, -2.0, {"/run/system_seconds[0] = -2 is out of range"}},
    };
    for (const Edit& e : edits) {
      CAPTURE(e.dataset);
      fs::copy_file(r.ckpt, r.bad(), fs::copy_options::overwrite_existing);
      std::vector<double> v = test::read_doubles(r.bad(), e.dataset);
      REQUIRE(e.index < v.size());
      v[e.index] = e.value;
      test::rewrite_doubles(r.bad(), e.dataset, v);
      std::vector<std::string> words = e.words;
      words.push_back(e.words[0].find("out of range") != std::string::npos ? "out of range" : "corrupt");
      r.refused(words);
    }
    // Integer counts out of range.
    struct IntEdit {
      std::string dataset;
      std::int64_t value;
      std::string words;
    };
    for (const IntEdit& e : std::vector<IntEdit>{{"/run/rows", -1, "/run/rows = -1"},
                                                 {"/run/snapshots", 1000000, "/run/snapshots = 1000000"},
                                                 {"/state/clock/step", 301, "disagrees with its header"},
                                                 {"/state/contact/last_detection_step", 5000, "last_detection_step = 5000"},
                                                 {"/run/stage", 7, "stage"}}) {
      CAPTURE(e.dataset);
      fs::copy_file(r.ckpt, r.bad(), fs::copy_options::overwrite_existing);
      test::rewrite_dataset<std::int64_t>(r.bad(), e.dataset, {e.value}, H5T_NATIVE_INT64, H5T_STD_I64LE);
      r.refused({e.words});
    }
  }

  TEST_CASE("a resealed checkpoint with a dataset of the wrong length or type is refused by validation not the checksum") {
    Stopped r("ckpt_sizes");
    const auto x = test::read_doubles(r.ckpt, "/state/node/position_x");
    fs::copy_file(r.ckpt, r.bad());
    test::rewrite_doubles(r.bad(), "/state/node/position_x", std::vector<double>(x.begin(), x.end() - 1));
    r.refused({"/state/node/position_x has " + std::to_string(x.size() - 1) + " values",
               "the scene's world has " + std::to_string(x.size())});
    fs::copy_file(r.ckpt, r.bad(), fs::copy_options::overwrite_existing);
    test::rewrite_doubles(r.bad(), "/state/contact/margin", {1e-3, 1e-3});
    r.refused({"/state/contact/margin has 2 values", "expected 1"});
    // A contact pair column one longer than the others.
    const auto a = test::read_dataset<std::int32_t>(r.ckpt, "/state/pairs/a", H5T_NATIVE_INT32);
    fs::copy_file(r.ckpt, r.bad(), fs::copy_options::overwrite_existing);
    std::vector<std::int32_t> longer = a;
    longer.push_back(0);
    test::rewrite_dataset(r.bad(), "/state/pairs/a", longer, H5T_NATIVE_INT32, H5T_STD_I32LE);
    r.refused({"contact pair columns", "different lengths"});
    // An element index beyond the world.
    REQUIRE_FALSE(a.empty());
    std::vector<std::int32_t> far = a;
    far[0] = 1 << 30;
    fs::copy_file(r.ckpt, r.bad(), fs::copy_options::overwrite_existing);
    test::rewrite_dataset(r.bad(), "/state/pairs/a", far, H5T_NATIVE_INT32, H5T_STD_I32LE);
    r.refused({"contact pair 0", "does not fit the world"});
    // Positions stored as 32-bit floats.
    fs::copy_file(r.ckpt, r.bad(), fs::copy_options::overwrite_existing);
    std::vector<float> xf(x.begin(), x.end());
    test::rewrite_dataset(r.bad(), "/state/node/position_x", xf, H5T_NATIVE_FLOAT, H5T_IEEE_F32LE);
    r.refused({"/state/node/position_x has the wrong type"});
  }

  TEST_CASE("a checkpoint path that is a directory or a device or a link to a device or missing is refused saying so") {
    Stopped r("ckpt_paths");
    fs::create_directory(r.bad());
    r.refused({"is a directory"});
    fs::remove(r.bad());
    fs::create_symlink("/dev/zero", r.bad());
    r.refused({"is a character device", "symbolic link"});
    fs::remove(r.bad());
    r.refused({"does not exist"});
    test::expect_refused(r.s, "resume /dev/zero", {"'/dev/zero'", "is a character device"});
    test::expect_refused(r.s, "run " + test::Sandbox::q(r.scene) + " --resume /dev/null",
                         {"'/dev/null'", "is a character device"});
  }

  TEST_CASE("resume --allow-other-build continues a checkpoint of another build noting it in meta and still refuses another scene or world") {
    Stopped r("ckpt_other_build");
    const CheckpointHeader mine = read_checkpoint_header(r.ckpt.string());
    const std::string other = "0.0.1 (executable 0123456789abcdef)";
    fs::copy_file(r.ckpt, r.bad());
    test::rewrite_root_string(r.bad(), "build", other);
    CHECK(read_checkpoint_header(r.bad().string()).build == other);
    r.refused({"was written by gouge " + other, "a bitwise continuation needs the build",
               "--allow-other-build"});
    // Another scene or world is refused even so.
    const fs::path scene_edit = r.s.dir.path / "scene_edit.h5";
    fs::copy_file(r.bad(), scene_edit);
    test::rewrite_root_string(scene_edit, "scene_hash", "0123456789abcdef");
    test::expect_refused(r.s, "resume " + test::Sandbox::q(scene_edit) + " --allow-other-build",
                         {scene_edit.string(), "was written for scene", "same scene text"});
    fs::remove(scene_edit);
    const fs::path world_edit = r.s.dir.path / "world_edit.h5";
    fs::copy_file(r.bad(), world_edit);
    test::rewrite_root_string(world_edit, "world_hash", "0123456789abcdef");
    test::expect_refused(r.s, "resume " + test::Sandbox::q(world_edit) + " --allow-other-build",
                         {world_edit.string(), "builds a different world"});
    fs::remove(world_edit);
    // With the flag: it continues, warns and notes it in /meta.
    std::string out, err;
    const int rc = r.s.gouge(
        "resume " + test::Sandbox::q(r.bad()) + " -q --allow-other-build --stop-after 400", out, err);
    INFO(err);
    REQUIRE(rc == 0);
    CHECK(err.find("not a bitwise continuation") != std::string::npos);
    CHECK(err.find(other) != std::string::npos);
    const fs::path results = r.s.dir.path / "run.h5";
    CHECK(test::string_attribute(results, "/meta", "bitwise_continuation") == "no");
    CHECK(test::string_attribute(results, "/meta", "continued_from_build") == other);
    CHECK(test::string_attribute(results, "/meta", "continued_by_build") == mine.build);
    const std::string note = test::string_attribute(results, "/meta", "other_build_continuations");
    CHECK(note.find("at step 300 from a checkpoint of gouge " + other + " by gouge " + mine.build) !=
          std::string::npos);
    CHECK(test::string_attribute(results, "/meta", "build") == mine.build);  // the original run's
    CHECK(test::time_rows(results.string()) > 0);
  }

  TEST_CASE("in process: read_checkpoint refuses a resealed edit and a written checkpoint passes its own seal") {
    test::TempDir tmp("ckpt_inproc_seal");
    const SceneSpec spec = parse_scene_file(kStaged);
    Simulation sim(spec);
    RunOptions opt;
    opt.progress = false;
    opt.checkpoint_path = (tmp.path / "c.h5").string();
    opt.stop_after = 40;
    REQUIRE(sim.run(opt).interrupted);
    const std::vector<unsigned char> bytes = read_sealed(opt.checkpoint_path);
    CHECK(bytes.size() == fs::file_size(opt.checkpoint_path));
    CHECK_NOTHROW(check_sealed("x", bytes));
    std::vector<unsigned char> changed = bytes;
    changed[bytes.size() / 3] ^= 1;  // a single bit
    CHECK_THROWS_WITH_AS(check_sealed("x", changed), doctest::Contains("is corrupt"), InputError);
    const fs::path copy = tmp.path / "nan.h5";
    fs::copy_file(opt.checkpoint_path, copy);
    auto v = test::read_doubles(copy, "/state/node/velocity_x");
    v.back() = std::numeric_limits<double>::quiet_NaN();
    test::rewrite_doubles(copy, "/state/node/velocity_x", v);
    Simulation again(spec);
    RunCursor cur;
    const CheckpointHeader h = read_checkpoint_header(copy.string());
    CHECK_THROWS_WITH_AS(read_checkpoint(copy.string(), h, again.world(), cur),
                         doctest::Contains("/state/node/velocity_x holds NaN"), InputError);
  }
}
