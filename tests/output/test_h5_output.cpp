// SPDX-License-Identifier: GPL-3.0-or-later
// Tests for H5Output: the HDF5 layout read back with the HDF5 C API, the XDMF index, errors,
// that a writer killed with SIGKILL leaves a file that opens, and the append mode of a resume.
// (The suite is not called "output": doctest's CTest discovery script has a variable of that
// name, and a suite named like it loses its label.)
#include <doctest/doctest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "engine/errors.hpp"
#include "engine/output/h5_output.hpp"

namespace {

namespace fs = std::filesystem;

// A fresh directory under the system temp dir, removed with everything in it at scope exit.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("gouge_h5_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

gouge::RunMetadata sample_meta() {
  gouge::RunMetadata meta;
  meta.scene_path = "scenes/shear.toml";
  meta.scene_text = "[run]\ndt = 1e-6\n";
  meta.version = "0.1.0";
  meta.threads = 2;
  meta.dt = 1e-6;
  meta.planned_steps = 1000;
  meta.systems = {"contact", "forces", "integrate"};
  meta.command_line = "gouge run scenes/shear.toml";
  return meta;
}

// A unit square split into two triangles, as the engine would hand it over.
const std::vector<double> kX0{0, 1, 0, 1};
const std::vector<double> kY0{0, 0, 1, 1};
const std::vector<std::int32_t> kTriangles{0, 1, 2, 1, 3, 2};
const std::vector<std::int32_t> kElementBody{0, 1};

// Writes 2 series (scalar, width 3), 5 samples, the mesh and 2 snapshots.
void write_example(const std::string& path) {
  gouge::H5Output out(path, sample_meta());
  CHECK(out.add_series("energy/kinetic", 0, "J") == 0);
  CHECK(out.add_series("/walls/top/force", 3, "N") == 1);
  out.write_mesh(kX0, kY0, kTriangles, kElementBody);
  for (int i = 0; i < 5; ++i) {
    const std::array<double, 4> values{10.0 * i, 1.0 * i, 2.0 * i, 3.0 * i};
    out.append_sample(0.5 * i, 100 * i, values);
  }
  for (int k = 0; k < 2; ++k) {
    std::vector<double> x = kX0;
    for (double& v : x) v += 0.25 * k;
    const std::vector<double> vx{1.0 + k, 2, 3, 4};
    const std::vector<double> vy{5, 6, 7, 8.0 + k};
    const std::vector<double> stress{1, 2, 3, 4, 5, 6.0 + k};
    out.write_snapshot(0.1 * k, 7 * k, x, kY0, vx, vy, stress);
  }
  out.set_meta("wall_time", 12.5);
  out.set_meta("status", "finished");
}

struct Array {
  std::vector<hsize_t> dims;
  std::vector<double> values;
};

Array read_doubles(hid_t file, const char* name) {
  Array a;
  const hid_t dataset = H5Dopen2(file, name, H5P_DEFAULT);
  REQUIRE_MESSAGE(dataset >= 0, name);
  const hid_t space = H5Dget_space(dataset);
  const int rank = H5Sget_simple_extent_ndims(space);
  a.dims.resize(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, a.dims.data(), nullptr);
  a.values.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!a.values.empty()) {
    CHECK(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()) >=
          0);
  }
  H5Sclose(space);
  H5Dclose(dataset);
  return a;
}

std::string read_string_attribute(hid_t file, const char* object, const char* name) {
  const hid_t attribute = H5Aopen_by_name(file, object, name, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE_MESSAGE(attribute >= 0, object, " @", name);
  const hid_t type = H5Aget_type(attribute);
  REQUIRE(H5Tis_variable_str(type) > 0);
  char* text = nullptr;
  CHECK(H5Aread(attribute, type, &text) >= 0);
  std::string value = text != nullptr ? text : "";
  H5free_memory(text);
  H5Tclose(type);
  H5Aclose(attribute);
  return value;
}

double read_double_attribute(hid_t file, const char* object, const char* name) {
  const hid_t attribute = H5Aopen_by_name(file, object, name, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE_MESSAGE(attribute >= 0, object, " @", name);
  double value = 0;
  CHECK(H5Aread(attribute, H5T_NATIVE_DOUBLE, &value) >= 0);
  H5Aclose(attribute);
  return value;
}

std::int64_t read_int64_attribute(hid_t file, const char* object, const char* name) {
  const hid_t attribute = H5Aopen_by_name(file, object, name, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE_MESSAGE(attribute >= 0, object, " @", name);
  std::int64_t value = 0;
  CHECK(H5Aread(attribute, H5T_NATIVE_INT64, &value) >= 0);
  H5Aclose(attribute);
  return value;
}

std::vector<std::string> read_strings(hid_t file, const char* name) {
  const hid_t dataset = H5Dopen2(file, name, H5P_DEFAULT);
  REQUIRE_MESSAGE(dataset >= 0, name);
  const hid_t type = H5Dget_type(dataset);
  const hid_t space = H5Dget_space(dataset);
  std::vector<char*> raw(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  CHECK(H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) >= 0);
  std::vector<std::string> out(raw.begin(), raw.end());
  H5Dvlen_reclaim(type, space, H5P_DEFAULT, raw.data());
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(dataset);
  return out;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_SUITE("h5_output") {
  TEST_CASE("H5Output writes series and metadata and mesh and snapshots in the documented layout") {
    TempDir dir;
    const std::string path = (dir.path() / "run.h5").string();
    write_example(path);
    CHECK(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) == 0);

    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(file >= 0);

    SUBCASE("time series") {
      const Array time = read_doubles(file, "/time");
      CHECK(time.dims == std::vector<hsize_t>{5});
      CHECK(time.values == std::vector<double>{0, 0.5, 1.0, 1.5, 2.0});
      CHECK(read_string_attribute(file, "/time", "units") == "s");

      const hid_t step = H5Dopen2(file, "/step", H5P_DEFAULT);
      REQUIRE(step >= 0);
      const hid_t step_type = H5Dget_type(step);
      CHECK(H5Tget_class(step_type) == H5T_INTEGER);
      CHECK(H5Tget_size(step_type) == 8);
      std::array<std::int64_t, 5> steps{};
      CHECK(H5Dread(step, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, steps.data()) >= 0);
      CHECK(steps == std::array<std::int64_t, 5>{0, 100, 200, 300, 400});
      H5Tclose(step_type);
      H5Dclose(step);
      CHECK(read_string_attribute(file, "/step", "units") == "1");

      const Array kinetic = read_doubles(file, "/energy/kinetic");
      CHECK(kinetic.dims == std::vector<hsize_t>{5});
      CHECK(kinetic.values == std::vector<double>{0, 10, 20, 30, 40});
      CHECK(read_string_attribute(file, "/energy/kinetic", "units") == "J");

      const Array force = read_doubles(file, "/walls/top/force");
      CHECK(force.dims == std::vector<hsize_t>{5, 3});
      CHECK(force.values[3 * 4 + 0] == 4.0);
      CHECK(force.values[3 * 4 + 1] == 8.0);
      CHECK(force.values[3 * 4 + 2] == 12.0);
      CHECK(read_string_attribute(file, "/walls/top/force", "units") == "N");

      const hid_t dataset = H5Dopen2(file, "/walls/top/force", H5P_DEFAULT);
      const hid_t space = H5Dget_space(dataset);
      std::array<hsize_t, 2> max_dims{};
      H5Sget_simple_extent_dims(space, nullptr, max_dims.data());
      CHECK(max_dims[0] == H5S_UNLIMITED);
      CHECK(max_dims[1] == 3);
      const hid_t plist = H5Dget_create_plist(dataset);
      CHECK(H5Pget_layout(plist) == H5D_CHUNKED);
      H5Pclose(plist);
      H5Sclose(space);
      H5Dclose(dataset);
    }

    SUBCASE("metadata") {
      CHECK(read_string_attribute(file, "/meta", "version") == "0.1.0");
      CHECK(read_string_attribute(file, "/meta", "scene_path") == "scenes/shear.toml");
      CHECK(read_int64_attribute(file, "/meta", "threads") == 2);
      CHECK(read_double_attribute(file, "/meta", "dt") == 1e-6);
      CHECK(read_string_attribute(file, "/meta", "dt_units") == "s");
      CHECK(read_int64_attribute(file, "/meta", "planned_steps") == 1000);
      CHECK(read_string_attribute(file, "/meta", "command_line") == "gouge run scenes/shear.toml");
      CHECK(read_double_attribute(file, "/meta", "wall_time") == 12.5);
      CHECK(read_string_attribute(file, "/meta", "status") == "finished");
      const std::vector<std::string> scene = read_strings(file, "/meta/scene");
      REQUIRE(scene.size() == 1);
      CHECK(scene[0] == "[run]\ndt = 1e-6\n");
      CHECK(read_strings(file, "/meta/systems") ==
            std::vector<std::string>{"contact", "forces", "integrate"});
    }

    SUBCASE("mesh") {
      const Array reference = read_doubles(file, "/mesh/reference");
      CHECK(reference.dims == std::vector<hsize_t>{4, 2});
      CHECK(reference.values == std::vector<double>{0, 0, 1, 0, 0, 1, 1, 1});
      CHECK(read_string_attribute(file, "/mesh/reference", "units") == "m");
      const Array triangles = read_doubles(file, "/mesh/triangles");
      CHECK(triangles.dims == std::vector<hsize_t>{2, 3});
      CHECK(triangles.values == std::vector<double>{0, 1, 2, 1, 3, 2});
      const Array body = read_doubles(file, "/mesh/element_body");
      CHECK(body.dims == std::vector<hsize_t>{2});
      CHECK(body.values == std::vector<double>{0, 1});
    }

    SUBCASE("snapshots") {
      CHECK(read_double_attribute(file, "/snapshots/000001", "time") == doctest::Approx(0.1));
      CHECK(read_string_attribute(file, "/snapshots/000001", "time_units") == "s");
      CHECK(read_int64_attribute(file, "/snapshots/000001", "step") == 7);
      CHECK(read_int64_attribute(file, "/snapshots/000000", "step") == 0);
      const Array position = read_doubles(file, "/snapshots/000001/position");
      CHECK(position.dims == std::vector<hsize_t>{4, 2});
      CHECK(position.values == std::vector<double>{0.25, 0, 1.25, 0, 0.25, 1, 1.25, 1});
      CHECK(read_string_attribute(file, "/snapshots/000001/position", "units") == "m");
      const Array velocity = read_doubles(file, "/snapshots/000001/velocity");
      CHECK(velocity.dims == std::vector<hsize_t>{4, 2});
      CHECK(velocity.values == std::vector<double>{2, 5, 2, 6, 3, 7, 4, 9});
      CHECK(read_string_attribute(file, "/snapshots/000001/velocity", "units") == "m/s");
      const Array stress = read_doubles(file, "/snapshots/000001/stress");
      CHECK(stress.dims == std::vector<hsize_t>{2, 3});
      CHECK(stress.values == std::vector<double>{1, 2, 3, 4, 5, 7});
      CHECK(read_string_attribute(file, "/snapshots/000001/stress", "units") == "Pa");
    }

    H5Fclose(file);
  }

  TEST_CASE("H5Output writes an XDMF index that names the h5 file and every snapshot") {
    TempDir dir;
    write_example((dir.path() / "run.h5").string());
    const fs::path xdmf = dir.path() / "run.xdmf";
    REQUIRE(fs::exists(xdmf));
    CHECK_FALSE(fs::exists(dir.path() / "run.xdmf.tmp"));
    const std::string text = read_text(xdmf);
    CHECK(text.find("CollectionType=\"Temporal\"") != std::string::npos);
    CHECK(text.find("TopologyType=\"Triangle\"") != std::string::npos);
    CHECK(text.find(">run.h5:/mesh/triangles<") != std::string::npos);
    CHECK(text.find(">run.h5:/snapshots/000000/position<") != std::string::npos);
    CHECK(text.find(">run.h5:/snapshots/000001/position<") != std::string::npos);
    CHECK(text.find(">run.h5:/snapshots/000001/velocity<") != std::string::npos);
    CHECK(text.find(">run.h5:/snapshots/000001/stress<") != std::string::npos);
    CHECK(text.find(">run.h5:/mesh/element_body<") != std::string::npos);
    CHECK(text.find(dir.path().string()) == std::string::npos);
    CHECK(count_of(text, "<Time Value=") == 2);
    CHECK(text.find("<Time Value=\"0.10000000000000001\"/>") != std::string::npos);
  }

  TEST_CASE("H5Output rejects a path in a missing directory and creates nothing") {
    TempDir dir;
    const fs::path missing = dir.path() / "no_such_dir";
    const std::string path = (missing / "run.h5").string();
    try {
      gouge::H5Output out(path, sample_meta());
      FAIL("no InputError thrown");
    } catch (const gouge::InputError& e) {
      CHECK(std::string(e.what()).find(path) != std::string::npos);
    }
    CHECK_FALSE(fs::exists(missing));
    CHECK(fs::is_empty(dir.path()));
  }

  TEST_CASE("H5Output rejects misuse of its interface") {
    TempDir dir;
    gouge::H5Output out((dir.path() / "run.h5").string(), sample_meta());
    CHECK(out.path() == (dir.path() / "run.h5").string());
    out.add_series("energy/kinetic", 0, "J");
    CHECK_THROWS_AS(out.add_series("energy/kinetic", 0, "J"), std::invalid_argument);
    CHECK_THROWS_AS(out.add_series("time", 0, "s"), std::invalid_argument);
    CHECK_THROWS_AS(out.add_series("energy//x", 0, "J"), std::invalid_argument);
    try {
      out.add_series("energy/kinetic/below_a_dataset", 0, "J");
      FAIL("no runtime_error thrown");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()).find("/energy/kinetic/below_a_dataset") != std::string::npos);
    }
    const std::array<double, 2> two{1, 2};
    CHECK_THROWS_AS(out.append_sample(0, 0, two), std::invalid_argument);
    const std::array<double, 1> one{1};
    out.append_sample(0, 0, one);
    CHECK_THROWS_AS(out.add_series("late", 0, "1"), std::logic_error);
    const std::vector<double> stress(6, 0.0);
    CHECK_THROWS_AS(out.write_snapshot(0, 0, kX0, kY0, kX0, kY0, stress), std::logic_error);
    const std::vector<std::int32_t> bad{0, 1, 4};
    const std::vector<std::int32_t> body{0};
    CHECK_THROWS_AS(out.write_mesh(kX0, kY0, bad, body), std::invalid_argument);
    out.write_mesh(kX0, kY0, kTriangles, kElementBody);
    const std::vector<double> short_x{0, 1};
    CHECK_THROWS_AS(out.write_snapshot(0, 0, short_x, kY0, kX0, kY0, stress), std::invalid_argument);
  }

  TEST_CASE("H5Output leaves a readable file when the writer is killed with SIGKILL") {
    TempDir dir;
    const std::string path = (dir.path() / "killed.h5").string();
    constexpr int kSamples = 1500;  // more than one chunk of rows
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      try {
        gouge::H5Output out(path, sample_meta());
        out.add_series("energy/kinetic", 0, "J");
        out.add_series("walls/force", 3, "N");
        out.write_mesh(kX0, kY0, kTriangles, kElementBody);
        const std::vector<double> stress(6, 1.0);
        out.write_snapshot(0, 0, kX0, kY0, kX0, kY0, stress);
        for (int i = 0; i < kSamples; ++i) {
          const std::array<double, 4> values{1.0 * i, 2.0 * i, 3.0 * i, 4.0 * i};
          out.append_sample(0.1 * i, i, values);
        }
        ::raise(SIGKILL);
      } catch (...) {
      }
      ::_exit(1);
    }
    int status = 0;
    pid_t done = 0;
    for (int waited = 0; waited < 600 && done == 0; ++waited) {
      done = ::waitpid(child, &status, WNOHANG);
      if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (done == 0) {
      ::kill(child, SIGKILL);
      ::waitpid(child, &status, 0);
      FAIL("the child writer did not finish within 60 s");
    }
    REQUIRE(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == SIGKILL);

    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const Array time = read_doubles(file, "/time");
    CHECK(time.dims == std::vector<hsize_t>{kSamples});
    CHECK(time.values.back() == doctest::Approx(0.1 * (kSamples - 1)));
    const Array force = read_doubles(file, "/walls/force");
    CHECK(force.dims == std::vector<hsize_t>{kSamples, 3});
    CHECK(force.values.back() == 4.0 * (kSamples - 1));
    const Array position = read_doubles(file, "/snapshots/000000/position");
    CHECK(position.dims == std::vector<hsize_t>{4, 2});
    CHECK(H5Fclose(file) >= 0);
  }

  TEST_CASE("H5Output files open with h5py when the system Python has it") {
    const char* python = "/usr/bin/python3";
    if (!fs::exists(python) ||
        std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") != 0) {
      MESSAGE("skipped: /usr/bin/python3 with h5py is not installed");
      return;
    }
    TempDir dir;
    const fs::path h5 = dir.path() / "run.h5";
    write_example(h5.string());
    const fs::path script = dir.path() / "check.py";
    std::ofstream(script) << "import sys, h5py\n"
                             "f = h5py.File(sys.argv[1], 'r')\n"
                             "assert f['time'].shape == (5,)\n"
                             "assert f['walls/top/force'].shape == (5, 3)\n"
                             "assert f['walls/top/force'].attrs['units'] == 'N'\n"
                             "assert f['meta'].attrs['version'] == '0.1.0'\n"
                             "assert list(f['meta/systems'].asstr()[()]) == "
                             "['contact', 'forces', 'integrate']\n"
                             "assert f['snapshots/000001/velocity'][3, 1] == 9.0\n";
    const std::string command = std::string(python) + " " + script.string() + " " + h5.string();
    CHECK(std::system(command.c_str()) == 0);
  }
}

TEST_SUITE("h5_output") {
  TEST_CASE("H5Output append mode: reopen and truncate rows and snapshots and continue without gaps") {
    TempDir dir;
    const std::string path = (dir.path() / "run.h5").string();
    write_example(path);  // 5 rows, 2 snapshots
    {
      gouge::H5Output out(path, gouge::H5Output::Append{});
      CHECK(out.rows() == 5);
      CHECK(out.snapshots() == 2);
      CHECK(out.add_series("energy/kinetic", 0, "J") == 0);
      CHECK(out.add_series("/walls/top/force", 3, "N") == 1);
      out.truncate(3, 1);
      CHECK(out.rows() == 3);
      CHECK(out.snapshots() == 1);
      const std::array<double, 4> values{-1, -2, -3, -4};
      out.append_sample(9.5, 950, values);
      out.write_snapshot(9.5, 950, kX0, kY0, kX0, kY0, std::vector<double>(6, 0.0));
      CHECK(out.meta_string("status") == "finished");
      out.remove_meta("status");
      CHECK(out.meta_string("status").empty());
    }
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(file >= 0);
    CHECK(read_doubles(file, "/time").values == std::vector<double>{0, 0.5, 1.0, 9.5});
    CHECK(read_doubles(file, "/energy/kinetic").values == std::vector<double>{0, 10, 20, -1});
    const Array force = read_doubles(file, "/walls/top/force");
    CHECK(force.dims == std::vector<hsize_t>{4, 3});
    CHECK(force.values.back() == -4);
    CHECK(H5Lexists(file, "/snapshots/000001", H5P_DEFAULT) > 0);
    CHECK(read_int64_attribute(file, "/snapshots/000001", "step") == 950);
    CHECK(H5Lexists(file, "/snapshots/000002", H5P_DEFAULT) == 0);
    H5Fclose(file);
    // The XDMF index lists the snapshots that remain.
    std::ifstream xdmf(dir.path() / "run.xdmf");
    std::stringstream text;
    text << xdmf.rdbuf();
    CHECK(text.str().find("/snapshots/000001/position") != std::string::npos);
    CHECK(text.str().find("/snapshots/000002/") == std::string::npos);
  }

  TEST_CASE("H5Output append mode refuses files that do not fit") {
    TempDir dir;
    const std::string path = (dir.path() / "run.h5").string();
    CHECK_THROWS_AS(gouge::H5Output(path, gouge::H5Output::Append{}), gouge::InputError);
    write_example(path);
    gouge::H5Output out(path, gouge::H5Output::Append{});
    CHECK_THROWS_WITH_AS(out.add_series("/energy/strain", 0, "J"),
                         doctest::Contains("has no dataset /energy/strain"), gouge::InputError);
    CHECK_THROWS_WITH_AS(out.add_series("/walls/top/force", 2, "N"),
                         doctest::Contains("has width 3, this scene writes 2"), gouge::InputError);
    CHECK_THROWS_WITH_AS(out.truncate(6, 0), doctest::Contains("the checkpoint counts 6"),
                         gouge::InputError);
  }
}
