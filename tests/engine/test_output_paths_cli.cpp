// SPDX-License-Identifier: GPL-3.0-or-later
// Outputs that are inputs, end to end: a results file, XDMF index or checkpoint (or its .prev or
// .tmp) that is the scene, a mesh, the checkpoint resumed from or another output, by name or
// by a hard or symbolic link, and an output directory that cannot be written, exit 2 naming
// both paths on standard error, before anything is written: no file appears, and every input
// keeps its bytes and modification time.
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "tests/refusal.hpp"

namespace fs = std::filesystem;

namespace {

// A scene with one body meshed from a file beside it, in a sandbox of its own.
struct Setup : gouge::test::Sandbox {
  fs::path scene, mesh;

  explicit Setup(const std::string& tag) : Sandbox("paths_" + tag) {
    scene = dir.path / "scene.toml";
    mesh = dir.path / "mesh.msh";
    fs::copy_file(fs::path(GOUGE_SOURCE_DIR) / "tests/data/meshes/square_v41.msh", mesh);
    std::ofstream(scene) << "[run]\nsteps = 6\n[output]\nsnapshot_every = 2\n"
                            "[[material]]\nname = \"m\"\ndensity = 1000\nyoung = 1e6\n"
                            "poisson = 0.3\n[[body]]\nname = \"b\"\nmaterial = \"m\"\n"
                            "shape = \"mesh\"\nfile = \"mesh.msh\"\nscale = \"1 mm\"\n";
  }
};

using gouge::test::expect_refused;

// "results file 'OUT' is the scene file 'SCENE'": the two paths of a clash, as quoted.
std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

}  // namespace

TEST_SUITE("bad_input") {
  TEST_CASE("the fixture scene of the output-path refusals runs") {
    Setup s("ok");
    s.run_ok("run " + s.q(s.scene) + " -q -o " + s.q(s.dir.path / "ok.h5"));
    CHECK(fs::exists(s.dir.path / "ok.h5"));
    CHECK(fs::exists(s.dir.path / "ok.xdmf"));
  }

  TEST_CASE("-o equal to the scene file exits 2 and leaves the scene alone") {
    Setup s("o_scene");
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(s.scene),
                   {"results file " + quoted(s.scene), "is the scene file " + quoted(s.scene), "-o"});
    // The same through [output] file, relative to the working directory.
    expect_refused(s, "run " + s.q(s.scene) + " -q --set output.file=" + s.q(s.scene),
                   {"results file " + quoted(s.scene), "is the scene file"});
  }

  TEST_CASE("-o equal to the mesh file exits 2 naming the mesh and the body") {
    Setup s("o_mesh");
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(s.mesh),
                   {"results file " + quoted(s.mesh), "is the mesh file of body 'b' " + quoted(s.mesh)});
  }

  TEST_CASE("-o a hard link or a symbolic link to the scene or the mesh exits 2") {
    Setup s("o_links");
    const fs::path hard = s.dir.path / "hard.h5", soft = s.dir.path / "soft.h5",
                   soft_mesh = s.dir.path / "soft_mesh.h5";
    fs::create_hard_link(s.scene, hard);
    fs::create_symlink(s.scene, soft);
    fs::create_symlink(s.mesh, soft_mesh);
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(hard),
                   {"results file " + quoted(hard), "is the scene file " + quoted(s.scene)});
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(soft),
                   {"results file " + quoted(soft), "is the scene file " + quoted(s.scene)});
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(soft_mesh),
                   {"results file " + quoted(soft_mesh), "is the mesh file of body 'b'"});
    // A symbolic link in the directory part: the scene's directory under another name.
    const fs::path alias = s.logs.path / "alias";
    fs::create_directory_symlink(s.dir.path, alias);
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(alias / "scene.toml"),
                   {quoted(alias / "scene.toml"), "is the scene file " + quoted(s.scene)});
  }

  TEST_CASE("-o an existing run's XDMF index or a results file whose index is the scene exits 2") {
    Setup s("o_xdmf");
    s.run_ok("run " + s.q(s.scene) + " -q -o " + s.q(s.dir.path / "old.h5"));
    const fs::path xdmf = s.dir.path / "old.xdmf";
    REQUIRE(fs::exists(xdmf));
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(xdmf),
                   {"results file " + quoted(xdmf), "the XDMF index is written beside it"});
    // r.h5's index r.xdmf is a link to the scene: writing the index would replace the link, but
    // the identity check refuses any output that is an input.
    fs::create_symlink(s.scene, s.dir.path / "r.xdmf");
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(s.dir.path / "r.h5"),
                   {"XDMF index " + quoted(s.dir.path / "r.xdmf"), "is the scene file " + quoted(s.scene)});
  }

  TEST_CASE("an output into a folder that is missing or a file or is a directory itself exits 2") {
    Setup s("o_dirs");
    const fs::path missing = s.dir.path / "no_dir" / "r.h5", under_file = s.scene / "r.h5";
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(missing),
                   {quoted(missing), quoted(missing.parent_path()) + " does not exist"});
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(under_file),
                   {quoted(under_file), quoted(s.scene) + " is not a directory"});
    fs::create_directory(s.dir.path / "sub.h5");
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(s.dir.path / "sub.h5"),
                   {quoted(s.dir.path / "sub.h5"), "is not a regular file (it is a directory)"});
  }

  TEST_CASE("errors go to standard error and reports to standard output") {
    Setup s("streams");
    std::string out, err;
    CHECK(s.gouge("check " + s.q(s.dir.path / "missing.toml"), out, err) == 2);
    CHECK(out.empty());
    CHECK(err.find("missing.toml") != std::string::npos);
    CHECK(s.gouge("check " + s.q(s.scene), out, err) == 0);
    CHECK(out.find("scene ") == 0);
    CHECK(err.find("error") == std::string::npos);
  }
}

TEST_SUITE("checkpoint") {
  TEST_CASE("--checkpoint equal to the scene or the mesh exits 2 and leaves no .prev behind") {
    Setup s("ck_scene");
    const fs::path out = s.dir.path / "r.h5";
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(out) + " --checkpoint " + s.q(s.scene),
                   {"checkpoint file " + quoted(s.scene), "is the scene file " + quoted(s.scene),
                    "--checkpoint"});
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(out) + " --checkpoint " + s.q(s.mesh),
                   {"checkpoint file " + quoted(s.mesh), "is the mesh file of body 'b'"});
    CHECK_FALSE(fs::exists(s.dir.path / "scene.prev.toml"));
  }

  TEST_CASE("[checkpoint] file equal to the scene exits 2") {
    Setup s("ck_file");
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(s.dir.path / "r.h5") +
                          " --set checkpoint.file=" + s.q(s.scene),
                   {"checkpoint file " + quoted(s.scene), "is the scene file", "[checkpoint] file"});
  }

  TEST_CASE("a checkpoint whose .prev or .tmp is the scene exits 2") {
    Setup s("ck_prev");
    // c.toml's previous checkpoint is c.prev.toml: make that the scene's hard link.
    fs::create_hard_link(s.scene, s.dir.path / "c.prev.toml");
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(s.dir.path / "r.h5") +
                          " --checkpoint " + s.q(s.dir.path / "c.toml"),
                   {"previous checkpoint file " + quoted(s.dir.path / "c.prev.toml"),
                    "is the scene file " + quoted(s.scene)});
    fs::create_symlink(s.scene, s.dir.path / "d.h5.tmp");
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(s.dir.path / "r.h5") +
                          " --checkpoint " + s.q(s.dir.path / "d.h5"),
                   {"checkpoint's temporary file " + quoted(s.dir.path / "d.h5.tmp"),
                    "is the scene file " + quoted(s.scene)});
  }

  TEST_CASE("--checkpoint equal to -o exits 2 and so does a link to -o") {
    Setup s("ck_results");
    const fs::path out = s.dir.path / "r.h5";
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(out) + " --checkpoint " + s.q(out),
                   {"checkpoint file " + quoted(out), "is the results file " + quoted(out)});
    // An existing results file and a link to it as the checkpoint.
    s.run_ok("run " + s.q(s.scene) + " -q -o " + s.q(out));
    fs::create_symlink(out, s.dir.path / "link.h5");
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(out) + " --checkpoint " +
                          s.q(s.dir.path / "link.h5"),
                   {"checkpoint file " + quoted(s.dir.path / "link.h5"), "is the results file " + quoted(out)});
  }

  TEST_CASE("resume with -o or --checkpoint an input exits 2 and keeps the checkpoint") {
    Setup s("ck_resume");
    const fs::path out = s.dir.path / "r.h5", ckpt = s.dir.path / "r.checkpoint.h5";
    s.run_ok("run " + s.q(s.scene) + " -q -o " + s.q(out) + " --stop-after 2");
    REQUIRE(fs::exists(ckpt));
    expect_refused(s, "resume " + s.q(ckpt) + " -q -o " + s.q(ckpt),
                   {"results file " + quoted(ckpt), "is the checkpoint resumed from " + quoted(ckpt)});
    expect_refused(s, "resume " + s.q(ckpt) + " -q -o " + s.q(s.scene),
                   {"results file " + quoted(s.scene), "is the scene file " + quoted(s.scene)});
    expect_refused(s, "resume " + s.q(ckpt) + " -q --checkpoint " + s.q(s.mesh),
                   {"checkpoint file " + quoted(s.mesh), "is the mesh file of body 'b'"});
    expect_refused(s, "resume " + s.q(ckpt) + " -q --checkpoint " + s.q(out),
                   {"checkpoint file " + quoted(out), "is the results file " + quoted(out)});
    // Its own checkpoint replacing the one it resumed from is the design (read whole first).
    s.run_ok("resume " + s.q(ckpt) + " -q");
  }

  TEST_CASE("a checkpoint into a folder that cannot be written exits 2 before the first step") {
    Setup s("ck_dirs");
    const fs::path out = s.dir.path / "r.h5";
    const fs::path missing = s.dir.path / "no_dir" / "c.h5", under_file = s.scene / "c.h5";
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(out) + " --checkpoint " + s.q(missing),
                   {"checkpoint file " + quoted(missing), quoted(missing.parent_path()) + " does not exist"});
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(out) + " --checkpoint " + s.q(under_file),
                   {"checkpoint file " + quoted(under_file), quoted(s.scene) + " is not a directory"});
    fs::create_directory(s.dir.path / "c.h5");
    expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(out) + " --checkpoint " +
                          s.q(s.dir.path / "c.h5"),
                   {quoted(s.dir.path / "c.h5"), "is not a regular file (it is a directory)"});
    fs::remove(s.dir.path / "c.h5");
    const fs::path ro = s.dir.path / "read_only";
    fs::create_directory(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() == 0) {
      MESSAGE("running as root: permission bits do not stop root's writes, so the read-only "
              "folder case is skipped (the missing folder and the file-as-folder cases stand in)");
    } else {
      expect_refused(s, "run " + s.q(s.scene) + " -q -o " + s.q(out) + " --checkpoint " +
                            s.q(ro / "c.h5"),
                     {"checkpoint file " + quoted(ro / "c.h5"), quoted(ro) + " is not writable"});
    }
    fs::permissions(ro, fs::perms::owner_all);
  }
}
