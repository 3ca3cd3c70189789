// SPDX-License-Identifier: GPL-3.0-or-later
// Test helpers: one dataset of an open results file as doubles, and every floating-point
// dataset of a results file (except /meta), by path.
// HDF5 1.10 API (Debian 12).
#pragma once
#include <doctest/doctest.h>
#include <hdf5.h>

#include <map>
#include <string>
#include <vector>

namespace gouge::test {

inline std::vector<double> read_all(hid_t file, const char* name) {
  const hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  REQUIRE_MESSAGE(d >= 0, name);
  const hid_t sp = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  std::vector<double> v(static_cast<std::size_t>(n));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(d);
  return v;
}

inline std::map<std::string, std::vector<double>> read_all_doubles(const std::string& path) {
  std::map<std::string, std::vector<double>> out;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return out;
  struct Visit {
    hid_t file;
    std::map<std::string, std::vector<double>>* out;
  } visit{file, &out};
  H5Ovisit2(
      file, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        auto* v = static_cast<Visit*>(data);
        const std::string n = std::string("/") + name;
        if (info->type != H5O_TYPE_DATASET || n.rfind("/meta", 0) == 0) return 0;
        const hid_t d = H5Dopen2(v->file, n.c_str(), H5P_DEFAULT);
        const hid_t t = H5Dget_type(d);
        if (H5Tget_class(t) == H5T_FLOAT) {
          const hid_t s = H5Dget_space(d);
          std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
          if (!values.empty())
            H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
          (*v->out)[n] = std::move(values);
          H5Sclose(s);
        }
        H5Tclose(t);
        H5Dclose(d);
        return 0;
      },
      &visit, H5O_INFO_BASIC);
  H5Fclose(file);
  return out;
}

}  // namespace gouge::test
