// Reading a results file in tests: a whole dataset as doubles, and whether an attribute exists.
#pragma once
#include <doctest/doctest.h>
#include <hdf5.h>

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

}  // namespace gouge::test
