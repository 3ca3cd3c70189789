// SPDX-License-Identifier: GPL-3.0-or-later
// The Gmsh session: start-up with reproducible options, finalising, and Gmsh error translation.
#include "engine/mesh/gmsh_detail.hpp"

#include <gmsh.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <clocale>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace gouge::detail {
namespace {

bool gmsh_verbose() {
  const char* v = std::getenv("GOUGE_GMSH_VERBOSE");
  return v != nullptr && *v != '\0' && std::strcmp(v, "0") != 0;
}

// Options that other Gmsh versions may lack: skipped when missing.
void set_option_if_present(const char* name, double value) {
  try {
    gmsh::option::setNumber(name, value);
  } catch (...) {
    spdlog::debug("Gmsh has no option {}", name);
  }
}

// Whether Gmsh is initialised (ensure_gmsh sets it, FinalizeOnExit clears it).
bool gmsh_ready = false;

}  // namespace

void set_option(const char* name, double value) {
  try {
    gmsh::option::setNumber(name, value);
  } catch (...) {
    throw std::runtime_error(std::string("Gmsh: cannot set option ") + name);
  }
}

void ensure_gmsh() {
  if (gmsh_ready) return;
  rlimit stack{};
  const bool have_stack = getrlimit(RLIMIT_STACK, &stack) == 0;
  const char* loc = std::setlocale(LC_ALL, nullptr);
  const std::string locale = loc != nullptr ? loc : "C";
  try {
    gmsh::initialize(0, nullptr, false);
  } catch (...) {
    std::setlocale(LC_ALL, locale.c_str());
    throw std::runtime_error("Gmsh: initialisation failed");
  }
  std::setlocale(LC_ALL, locale.c_str());
  if (have_stack) setrlimit(RLIMIT_STACK, &stack);

  set_option("General.Terminal", gmsh_verbose() ? 1 : 0);
  set_option("General.AbortOnError", 2);
  set_option("General.NumThreads", 1);
  set_option_if_present("Mesh.MaxNumThreads1D", 1);
  set_option_if_present("Mesh.MaxNumThreads2D", 1);
  set_option_if_present("Mesh.MaxNumThreads3D", 1);
  set_option_if_present("Mesh.RandomSeed", 1);
  set_option("Mesh.Algorithm", 6);  // Frontal-Delaunay
  set_option("Mesh.ElementOrder", 1);
  set_option("Mesh.RecombineAll", 0);
  set_option_if_present("Mesh.MeshSizeFromCurvature", 0);
  set_option_if_present("Mesh.MeshSizeExtendFromBoundary", 1);
  set_option_if_present("Mesh.MeshSizeFromPoints", 1);
  set_option_if_present("Mesh.MeshSizeFactor", 1);
  set_option_if_present("Mesh.SwitchElementTags", 0);
  set_option_if_present("Geometry.MatchGeomAndMesh", 0);
  gmsh_ready = true;
}

NumericLocaleC::NumericLocaleC() {
  const char* l = std::setlocale(LC_NUMERIC, nullptr);
  saved_ = l != nullptr ? l : "C";
  std::setlocale(LC_NUMERIC, "C");
}

NumericLocaleC::~NumericLocaleC() { std::setlocale(LC_NUMERIC, saved_.c_str()); }

FinalizeOnExit::~FinalizeOnExit() {
  try {
    gmsh::finalize();
  } catch (...) {
    spdlog::debug("Gmsh: finalising failed");
  }
  gmsh_ready = false;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  if (from.empty()) return s;
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

}  // namespace gouge::detail
