// SPDX-License-Identifier: GPL-3.0-or-later
// Test helper: compares every dataset of two HDF5 files bit for bit (the C API, no h5py).
#pragma once
#include <hdf5.h>

#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace gouge::test {

// Paths of every dataset in the file, in HDF5's name order.
inline std::vector<std::string> dataset_paths(hid_t file) {
  std::vector<std::string> links, out;
  H5Lvisit(
      file, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
      },
      &links);
  for (const auto& l : links) {
    const hid_t o = H5Oopen(file, l.c_str(), H5P_DEFAULT);
    if (o < 0) continue;
    if (H5Iget_type(o) == H5I_DATASET) out.push_back("/" + l);
    H5Oclose(o);
  }
  return out;
}

// The raw bytes of a dataset in its native memory type; variable-length strings are read as
// the concatenated strings (each followed by a NUL).
inline std::string dataset_bytes(hid_t file, const std::string& path) {
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (d < 0) return "<cannot open>";
  const hid_t ftype = H5Dget_type(d);
  const hid_t space = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::string out = "n=" + std::to_string(n) + ";";
  if (H5Tget_class(ftype) == H5T_STRING && H5Tis_variable_str(ftype) > 0) {
    const hid_t t = H5Tcopy(ftype);  // the file's own string type: no conversion
    std::vector<char*> p(static_cast<std::size_t>(n), nullptr);
    if (n > 0 && H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0) {
      out += "<unreadable>";
    } else if (n > 0) {
      for (char* s : p) out += std::string(s ? s : "") + '\0';
      H5Dvlen_reclaim(t, space, H5P_DEFAULT, p.data());
    }
    H5Tclose(t);
  } else {
    const hid_t mtype = H5Tget_native_type(ftype, H5T_DIR_ASCEND);
    std::string bytes(static_cast<std::size_t>(n) * H5Tget_size(mtype), '\0');
    if (n > 0) H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    out += bytes;
    H5Tclose(mtype);
  }
  H5Sclose(space);
  H5Tclose(ftype);
  H5Dclose(d);
  return out;
}

// The differences between two files' datasets (names present in one only, or contents that
// differ in any bit); empty when every dataset is bitwise identical. `count` gets the number
// of datasets compared.
inline std::vector<std::string> compare_datasets(const std::string& a_path, const std::string& b_path,
                                                 std::size_t* count = nullptr) {
  std::vector<std::string> diff;
  const hid_t a = H5Fopen(a_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t b = H5Fopen(b_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (a < 0 || b < 0) {
    diff.push_back("cannot open " + (a < 0 ? a_path : b_path));
  } else {
    const auto na = dataset_paths(a), nb = dataset_paths(b);
    if (na != nb) diff.push_back("different dataset lists");
    for (const auto& p : na) {
      if (dataset_bytes(a, p) != dataset_bytes(b, p)) diff.push_back(p);
    }
    if (count) *count = na.size();
  }
  if (a >= 0) H5Fclose(a);
  if (b >= 0) H5Fclose(b);
  return diff;
}

// A double attribute of /meta (NaN if absent).
inline double meta_double(const std::string& path, const char* key) {
  double v = std::numeric_limits<double>::quiet_NaN();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return v;
  const hid_t g = H5Gopen2(f, "/meta", H5P_DEFAULT);
  if (g >= 0 && H5Aexists(g, key) > 0) {
    const hid_t at = H5Aopen(g, key, H5P_DEFAULT);
    H5Aread(at, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(at);
  }
  if (g >= 0) H5Gclose(g);
  H5Fclose(f);
  return v;
}

// Rows of /time (-1 if the file or dataset cannot be opened).
inline long long time_rows(const std::string& path) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return -1;
  long long rows = -1;
  const hid_t d = H5Dopen2(f, "/time", H5P_DEFAULT);
  if (d >= 0) {
    const hid_t s = H5Dget_space(d);
    rows = H5Sget_simple_extent_npoints(s);
    H5Sclose(s);
    H5Dclose(d);
  }
  H5Fclose(f);
  return rows;
}

}  // namespace gouge::test
