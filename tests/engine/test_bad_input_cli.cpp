// SPDX-License-Identifier: GPL-3.0-or-later
// Bad input end to end: every scene of tests/data/bad_scenes makes `gouge run` exit 2 with a
// message containing the file's "# expect:" substring, and writes no output file; so does a
// scene on every mesh of tests/data/bad_meshes. Each run is bounded in memory (ulimit -v, not
// under AddressSanitizer, which reserves terabytes of address space) and time (timeout), so a
// reader that allocates from a count in the file, or hangs, fails here instead of passing.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/support.hpp"

namespace fs = std::filesystem;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr const char* kLimit = "";
#else
constexpr const char* kLimit = "ulimit -v 3000000; ";  // 3 GB of address space
#endif

// `gouge ARGS` under the memory limit and a 60 s timeout; the exit code (124: timed out).
int run_bounded(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string("sh -c \"") + kLimit + "exec timeout 60 " + GOUGE_BINARY +
                          " " + args + "\" > '" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Runs job(k) for k in [0, n) on a few threads (the runs wait on process start-up more than they
// compute); assertions stay on the calling thread, since doctest's are not thread-safe.
template <class Job>
void run_all(std::size_t n, Job job) {
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < 3; ++t)
    pool.emplace_back([&] {
      for (std::size_t k = next++; k < n; k = next++) job(k);
    });
  for (auto& t : pool) t.join();
}

std::vector<fs::path> corpus(const char* dir, const char* extension) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(GOUGE_SOURCE_DIR) / dir))
    if (e.path().extension() == extension) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_SUITE("bad_input") {
  TEST_CASE("each malformed scene exits 2 with a message naming the problem and writes no output") {
    const auto files = corpus("tests/data/bad_scenes", ".toml");
    REQUIRE(files.size() >= 50);
    gouge::test::TempDir tmp("bad_input");
    std::vector<int> rc(files.size());
    run_all(files.size(), [&](std::size_t k) {
      const fs::path& f = files[k];
      rc[k] = run_bounded("run '" + f.string() + "' -q -o '" + (tmp.path / (f.stem().string() + ".h5")).string() +
                              "'",
                          tmp.path / (f.stem().string() + ".log"));
    });
    for (std::size_t k = 0; k < files.size(); ++k) {
      const fs::path& f = files[k];
      const std::string text = gouge::test::slurp(f);
      const std::string tag = "# expect: ";
      REQUIRE_MESSAGE(text.rfind(tag, 0) == 0, f.filename().string() << " lacks '# expect:'");
      const std::string expect = text.substr(tag.size(), text.find('\n') - tag.size());
      const std::string msg = gouge::test::slurp(tmp.path / (f.stem().string() + ".log"));
      INFO(f.filename().string() << ": " << msg.substr(0, 2000));
      CHECK(rc[k] == 2);
      CHECK(msg.find(expect) != std::string::npos);
      CHECK(msg.find(f.filename().string()) != std::string::npos);
      CHECK(msg.size() < 2000);  // enormous values are clipped in messages
      CHECK_FALSE(fs::exists(tmp.path / (f.stem().string() + ".h5")));
    }
  }

  TEST_CASE("a scene on each malformed mesh exits 2 naming the mesh and the scene and writes no output") {
    const auto files = corpus("tests/data/bad_meshes", ".msh");
    REQUIRE(files.size() >= 40);
    gouge::test::TempDir tmp("bad_mesh_cli");
    std::vector<int> rc(files.size());
    run_all(files.size(), [&](std::size_t k) {
      const fs::path& f = files[k];
      const fs::path scene = tmp.path / (f.stem().string() + ".toml");
      {
        std::ofstream s(scene);
        s << "[run]\nsteps = 5\n[[material]]\nname = \"m\"\ndensity = 1000\nyoung = 1e6\n"
             "poisson = 0.3\n[[body]]\nname = \"b\"\nmaterial = \"m\"\nshape = \"mesh\"\nfile = \""
          << f.string() << "\"\nscale = \"1 mm\"\n";
      }
      rc[k] = run_bounded("run '" + scene.string() + "' -q -o '" +
                              (tmp.path / (f.stem().string() + ".h5")).string() + "'",
                          tmp.path / (f.stem().string() + ".log"));
    });
    for (std::size_t k = 0; k < files.size(); ++k) {
      const fs::path& f = files[k];
      const std::string msg = gouge::test::slurp(tmp.path / (f.stem().string() + ".log"));
      INFO(f.filename().string() << ": " << msg.substr(0, 2000));
      CHECK(rc[k] == 2);
      CHECK(msg.find(f.filename().string()) != std::string::npos);
      CHECK(msg.find(f.stem().string() + ".toml:8: body 'b'") != std::string::npos);
      CHECK(msg.size() < 2000);
      CHECK_FALSE(fs::exists(tmp.path / (f.stem().string() + ".h5")));
    }
  }

  TEST_CASE("an enormous scene file is refused without reading it") {
    gouge::test::TempDir tmp("huge_scene");
    const fs::path scene = tmp.path / "huge.toml";
    { std::ofstream(scene) << "[run]\nsteps = 1\n"; }
    fs::resize_file(scene, 64u << 20);  // sparse: no disk space used
    const int rc = run_bounded("check '" + scene.string() + "'", tmp.path / "huge.log");
    CHECK(rc == 2);
    CHECK(gouge::test::slurp(tmp.path / "huge.log").find("scene files are limited to") !=
          std::string::npos);
  }

  TEST_CASE("a missing scene file and an unknown subcommand exit 2") {
    gouge::test::TempDir tmp("bad_cli");
    CHECK(gouge::test::run_gouge("check no_such_scene.toml", tmp.path / "a.log") == 2);
    CHECK(gouge::test::slurp(tmp.path / "a.log").find("no_such_scene.toml") != std::string::npos);
    CHECK(gouge::test::run_gouge("frobnicate x", tmp.path / "b.log") == 2);
    CHECK(gouge::test::run_gouge("resume", tmp.path / "c.log") == 2);
    CHECK(gouge::test::run_gouge("resume no_such_checkpoint.h5", tmp.path / "d.log") == 2);
    CHECK(gouge::test::slurp(tmp.path / "d.log").find("no_such_checkpoint.h5") != std::string::npos);
  }
}

TEST_SUITE("bad_input") {
  TEST_CASE("a thread count that is not a whole number from 0 to 4 x the hardware threads exits 2 and writes nothing") {
    gouge::test::TempDir dir("gouge_bad_threads");
    const std::string scene = std::string(GOUGE_SOURCE_DIR) + "/scenarios/verification/hertz.toml";
    const std::string huge(300, '9');
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"--threads abc", "wants a whole number of threads"},
        {"--threads 1.5", "wants a whole number of threads"},
        {"--threads 99999", "is out of range: 0 (all cores) to"},
        {"--threads -3", "is out of range: 0 (all cores) to"},
        {"--threads " + huge, "wants a whole number of threads"},
        {"--set run.threads=500", "run.threads = 500 is out of range: 0 (all cores) to"},
    };
    for (const auto& [args, expect] : cases) {
      const fs::path out = dir.path / "o.h5", so = dir.path / "stdout.log", se = dir.path / "stderr.log";
      const int rc = gouge::test::run_gouge("run " + scene + " " + args + " --max-steps 1 -q -o " + out.string(), so, se);
      const std::string err = gouge::test::slurp(se);
      INFO(args, " -> ", err);
      CHECK(rc == 2);
      CHECK(err.find(expect) != std::string::npos);
      CHECK(err.size() < 400);  // the 300-digit count is cut in the message
      CHECK(gouge::test::slurp(so).empty());
      CHECK_FALSE(fs::exists(out));
    }
  }
}
