// SPDX-License-Identifier: GPL-3.0-or-later
// read_msh: a .msh file read, screened (msh_screen.hpp) and handed to Gmsh as a private copy.
#include "engine/mesh/mesh.hpp"

#include <gmsh.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ios>
#include <iterator>
#include <stdexcept>
#include <string>
#include <system_error>

#include "engine/errors.hpp"
#include "engine/mesh/gmsh_detail.hpp"
#include "engine/mesh/msh_screen.hpp"

namespace gouge {
using namespace detail;
namespace {

namespace fs = std::filesystem;

// A private temporary directory holding one file, removed with the object.
class PrivateFile {
 public:
  PrivateFile(const std::string& content, const std::string& origin) {
    std::string templ = (fs::temp_directory_path() / "gouge-msh-XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr)
      throw std::runtime_error(origin + ": cannot create a temporary directory");
    dir_ = templ;
    file_ = dir_ / "mesh.msh";
    std::ofstream out(file_, std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      remove();
      throw std::runtime_error(origin + ": cannot write a temporary copy in " + dir_.string());
    }
  }
  ~PrivateFile() { remove(); }
  PrivateFile(const PrivateFile&) = delete;
  PrivateFile& operator=(const PrivateFile&) = delete;
  std::string path() const { return file_.string(); }

 private:
  void remove() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_, file_;
};

std::string read_file_bytes(const std::string& path, const std::string& origin) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw InputError(origin + ": cannot access the file: " + ec.message());
  if (!fs::exists(st)) throw InputError(origin + ": file not found");
  if (fs::is_directory(st)) throw InputError(origin + ": is a directory, not a mesh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(origin + ": cannot open the file for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(origin + ": error while reading the file");
  return bytes;
}

}  // namespace

MeshData read_msh(const std::string& path) {
  const std::string origin = "mesh file '" + path + "'";
  ensure_gmsh();
  const NumericLocaleC locale;
  const std::string bytes = read_file_bytes(path, origin);
  const std::string screened = screen_msh(bytes, origin);
  const PrivateFile copy(screened, origin);
  const FinalizeOnExit clear;
  MeshData m;
  gmsh_call(
      origin,
      [&] {
        gmsh::clear();
        gmsh::merge(copy.path());
        m = extract_model(origin);
      },
      copy.path(), path);
  return m;
}

}  // namespace gouge
