// SPDX-License-Identifier: GPL-3.0-or-later
// read_msh: a .msh file read, screened (msh_screen.hpp) and handed to Gmsh as a private copy.
#include "engine/mesh/mesh.hpp"

#include <gmsh.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ios>
#include <optional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <system_error>

#include "engine/errors.hpp"
#include "engine/input_file.hpp"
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
  // A directory, device, pipe or socket (or a link to one) is refused unread: /dev/zero would
  // be read forever.
  if (const auto problem = regular_file_problem(path))
    throw InputError(origin + " " + *problem + " (a mesh file is expected)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(origin + ": cannot open the file for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(origin + ": error while reading the file");
  return bytes;
}

}  // namespace

namespace detail {

MeshData read_msh_bytes(const std::string& bytes, const std::string& origin,
                        const std::string& path, bool keep_session) {
  ensure_gmsh();
  const NumericLocaleC locale;
  std::optional<FinalizeOnExit> clear;
  if (!keep_session) clear.emplace();
  const ScreenedMsh screened = screen_msh(bytes, origin);
  const PrivateFile copy(screened.text, origin);
  MeshData m;
  gmsh_call(
      origin,
      [&] {
        gmsh::clear();
        gmsh::merge(copy.path());
        m = extract_model(origin, screened.tags);
      },
      copy.path(), path);
  return m;
}

}  // namespace detail

MeshData read_msh(const std::string& path) {
  std::string origin = "mesh file ";  // (not "..." + quote_cut(): GCC 12's -Wrestrict misfires)
  origin += quote_cut(path);
  return read_msh_bytes(read_file_bytes(path, origin), origin, path);
}

}  // namespace gouge
