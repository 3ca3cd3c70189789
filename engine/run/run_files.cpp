// SPDX-License-Identifier: GPL-3.0-or-later
// The run's files: what it reads and writes, and the checks that no output is an input.
#include "engine/run/run_files.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "engine/checkpoint/checkpoint.hpp"
#include "engine/errors.hpp"
#include "engine/output/h5_output.hpp"
#include "engine/scene/units.hpp"

namespace gouge {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kEcho = 300;  // characters of a path echoed in a message

std::string quoted(const std::string& path) {
  std::string q(1, '\'');
  q += clipped(path, kEcho);
  q += '\'';
  return q;
}

// The same file: the same device and inode when both exist (stat follows links), else the
// same path once the links in the existing part of each are resolved.
bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  const bool ea = ::stat(a.c_str(), &sa) == 0, eb = ::stat(b.c_str(), &sb) == 0;
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;
  std::error_code e1, e2;
  const fs::path ca = fs::weakly_canonical(a, e1), cb = fs::weakly_canonical(b, e2);
  return !e1 && !e2 && ca == cb;
}

// The directory an output is created in must exist and be writable, and the output, if it is
// there already, must be a regular file (a symbolic link counts as what it points to).
void check_writable(const RunFile& out) {
  const fs::path p(out.path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(out.what + " " + quoted(out.path) + ": directory " + quoted(dir.string()) +
                     (fs::exists(dir, ec) ? " is not a directory" : " does not exist") +
                     ": choose another " + out.option);
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(out.what + " " + quoted(out.path) + ": directory " + quoted(dir.string()) +
                     " is not writable: choose another " + out.option);
  const auto st = fs::status(p, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw InputError(out.what + " " + quoted(out.path) + " exists and is not a regular file" +
                     (fs::is_directory(st) ? " (it is a directory)" : "") + ": choose another " +
                     out.option);
}

}  // namespace

RunFiles run_files(const SceneSpec& spec, const std::string& results, const std::string& checkpoint,
                   const std::string& resume_from) {
  RunFiles f;
  if (!spec.path.empty()) f.inputs.push_back({"scene file", spec.path, "", 3});
  for (const BodySpec& b : spec.bodies)
    if (b.shape == ShapeKind::MeshFile)
      f.inputs.push_back({"mesh file of body '" + clipped(b.name, kEcho) + "'", b.file, "", 3});
  if (!resume_from.empty())
    f.inputs.push_back({"checkpoint resumed from", resume_from, "", 2});
  if (!results.empty()) {
    const std::string xdmf = xdmf_path_for(results);
    const std::string option = "-o (or [output] file)";
    f.outputs.push_back({"results file", results, option, 0});
    f.outputs.push_back({"XDMF index", xdmf, option, 0});
    f.outputs.push_back({"XDMF index's temporary file", xdmf + ".tmp", option, 0});
  }
  if (!checkpoint.empty()) {
    const std::string option = "--checkpoint (or [checkpoint] file)";
    f.outputs.push_back({"checkpoint file", checkpoint, option, 1});
    f.outputs.push_back({"previous checkpoint file", previous_checkpoint_path(checkpoint), option, 1});
    f.outputs.push_back({"checkpoint's temporary file", checkpoint + ".tmp", option, 1});
  }
  return f;
}

void check_run_files(const RunFiles& files) {
  const auto clash = [](const RunFile& out, const RunFile& other) {
    throw InputError(out.what + " " + quoted(out.path) + " is the " + other.what + " " +
                     quoted(other.path) + " (the same file): choose another " + out.option);
  };
  for (std::size_t i = 0; i < files.outputs.size(); ++i) {
    const RunFile& out = files.outputs[i];
    for (const RunFile& in : files.inputs) {
      const bool replaced_by_design = out.family == 1 && in.family == 2;
      if (!replaced_by_design && same_file(out.path, in.path)) clash(out, in);
    }
    for (std::size_t j = 0; j < i; ++j) {
      const RunFile& other = files.outputs[j];
      if (other.family != out.family && same_file(out.path, other.path)) clash(out, other);
    }
  }
  for (const RunFile& out : files.outputs) check_writable(out);
}

}  // namespace gouge
