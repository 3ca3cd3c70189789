// SPDX-License-Identifier: GPL-3.0-or-later
// The harness of the refusal tests (labels bad_input and checkpoint): a sandbox directory that
// holds a run's inputs, and `expect_refused`, which runs gouge there and checks that it exits 2
// with the expected words on standard error, creates no file and leaves every file's bytes and
// modification time as they were.
#pragma once
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/support.hpp"

namespace gouge::test {

// A fresh directory for a run's inputs (and whatever it writes), and one beside it for the
// logs, so that the sandbox holds only what the run writes.
struct Sandbox {
  TempDir dir, logs;
  int runs = 0;

  explicit Sandbox(const std::string& tag) : dir("sbx_" + tag), logs("sbx_log_" + tag) {}
  // A path in single quotes, for a command line.
  // (Built by appending: "'" + std::string&& sets off a false -Wrestrict warning in GCC 12.)
  static std::string q(const std::filesystem::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).push_back('\'');
    return s;
  }
  // Writes `text` to `name` in the sandbox; its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = dir.path / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // At most this long for one gouge call in a sandbox: a refusal takes seconds, so a hang (the
  // class of bug several refusals fix) fails the test with exit 124 instead of stalling CTest.
  static constexpr int kTimeoutSeconds = 300;
  // `gouge ARGS` with stdout and stderr apart, under coreutils' timeout; the exit code (124
  // when it timed out).
  int gouge(const std::string& args, std::string& out, std::string& err) {
    const auto o = logs.path / (std::to_string(++runs) + ".out");
    const auto e = logs.path / (std::to_string(runs) + ".err");
    const std::string cmd = "timeout -k 5 " + std::to_string(kTimeoutSeconds) + " " +
                            std::string(GOUGE_BINARY) + " " + args + " > " + q(o) + " 2> " + q(e);
    const int status = std::system(cmd.c_str());
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (rc == 124) MESSAGE("gouge did not finish within " << kTimeoutSeconds << " s: " << args.substr(0, 200));
    out = slurp(o);
    err = slurp(e);
    return rc;
  }
  // A run that must work (the fixtures of the refusals): exit 0.
  void run_ok(const std::string& args) {
    std::string out, err;
    const int rc = gouge(args, out, err);
    INFO(args << "\n" << err);
    REQUIRE(rc == 0);
  }
};

// Every file under `dir` (links as themselves) with its bytes and modification time.
struct Listing {
  std::set<std::string> names;
  std::map<std::string, std::string> bytes;
  std::map<std::string, std::filesystem::file_time_type> mtime;
};

inline Listing listing(const std::filesystem::path& dir) {
  Listing l;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string name = std::filesystem::relative(e.path(), dir).string();
    l.names.insert(name);
    if (e.is_symlink() || !e.is_regular_file()) continue;
    l.bytes[name] = slurp(e.path());
    l.mtime[name] = std::filesystem::last_write_time(e.path());
  }
  return l;
}

// `gouge ARGS` in `s` must exit 2 with every one of `words` in its message on standard error
// (no error on standard output, the message under `max_message` characters), create no file
// and leave every file's bytes and modification time as they were. The files' times are set an
// hour back first, so that a rewrite within the clock's resolution still shows. The standard
// error text is returned for further checks.
inline std::string expect_refused(Sandbox& s, const std::string& args,
                                  const std::vector<std::string>& words,
                                  std::size_t max_message = 2000) {
  namespace fs = std::filesystem;
  for (const auto& e : fs::recursive_directory_iterator(s.dir.path))
    if (!e.is_symlink() && e.is_regular_file())
      fs::last_write_time(e.path(), fs::last_write_time(e.path()) - std::chrono::hours(1));
  const Listing before = listing(s.dir.path);
  std::string out, err;
  const int rc = s.gouge(args, out, err);
  INFO("gouge " << args.substr(0, 400) << "\nstderr: " << err.substr(0, 4000)
                << "\nstdout: " << out.substr(0, 2000));
  CHECK(rc == 2);
  for (const auto& w : words) CHECK_MESSAGE(err.find(w) != std::string::npos, w);
  CHECK(err.find("error") != std::string::npos);
  CHECK(out.find("error") == std::string::npos);
  CHECK(err.size() < max_message);
  const Listing after = listing(s.dir.path);
  CHECK(after.names == before.names);  // no file created (nor removed)
  for (const auto& [name, bytes] : before.bytes) {
    INFO(name);
    CHECK(after.bytes.at(name) == bytes);
    CHECK(after.mtime.at(name) == before.mtime.at(name));
  }
  return err;
}

}  // namespace gouge::test
