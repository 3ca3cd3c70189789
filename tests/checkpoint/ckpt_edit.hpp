// SPDX-License-Identifier: GPL-3.0-or-later
// Test helpers that damage or edit a checkpoint copy: flip, cut and append bytes, rewrite a
// dataset or a string attribute with the HDF5 C API (then seal_file, so that validation and
// not the checksum meets the edit), and read a string attribute of a results file's /meta.
#pragma once
#include <doctest/doctest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/checkpoint/seal.hpp"
#include "tests/support.hpp"

namespace gouge::test {

inline void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// A copy of `from` at `to` with the byte at `offset` inverted.
inline void flip_byte(const std::filesystem::path& from, const std::filesystem::path& to,
                      std::size_t offset) {
  std::string b = slurp(from);
  REQUIRE(offset < b.size());
  b[offset] = static_cast<char>(~b[offset]);
  write_bytes(to, b);
}

// Where the data of the contiguous dataset `name` start in the file (H5Dget_offset counts
// from the start of the file, the user block included).
inline std::size_t dataset_offset(const std::filesystem::path& file, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const haddr_t a = H5Dget_offset(d);
  H5Dclose(d);
  H5Fclose(f);
  REQUIRE(a != HADDR_UNDEF);
  return static_cast<std::size_t>(a);
}

// Rewrites the dataset `name` of `file` with `values` (its type and, if `resize`, a new
// length), then reseals the file.
template <class T>
void rewrite_dataset(const std::filesystem::path& file, const std::string& name,
                     const std::vector<T>& values, hid_t mem_type, hid_t file_type) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  REQUIRE(H5Ldelete(f, name.c_str(), H5P_DEFAULT) >= 0);
  const hsize_t n = values.size();
  const hid_t s = H5Screate_simple(1, &n, nullptr);
  const hid_t d = H5Dcreate2(f, name.c_str(), file_type, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  REQUIRE(d >= 0);
  if (n > 0) REQUIRE(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
  H5Dclose(d);
  H5Sclose(s);
  H5Fclose(f);
  seal_file(file.string());
}

template <class T>
std::vector<T> read_dataset(const std::filesystem::path& file, const std::string& name, hid_t mem_type) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t s = H5Dget_space(d);
  std::vector<T> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  if (!v.empty()) H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

inline std::vector<double> read_doubles(const std::filesystem::path& f, const std::string& name) {
  return read_dataset<double>(f, name, H5T_NATIVE_DOUBLE);
}
inline void rewrite_doubles(const std::filesystem::path& f, const std::string& name,
                            const std::vector<double>& v) {
  rewrite_dataset(f, name, v, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE);
}

// The string attribute `key` on the object `object` of `file` ("" if it has none).
inline std::string string_attribute(const std::filesystem::path& file, const char* object,
                                    const char* key) {
  std::string value;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return value;
  const hid_t o = H5Oopen(f, object, H5P_DEFAULT);
  if (o >= 0 && H5Aexists(o, key) > 0) {
    const hid_t a = H5Aopen(o, key, H5P_DEFAULT);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    char* text = nullptr;
    if (H5Aread(a, t, &text) >= 0 && text) value = text;
    H5free_memory(text);
    H5Tclose(t);
    H5Aclose(a);
  }
  if (o >= 0) H5Oclose(o);
  H5Fclose(f);
  return value;
}

// Replaces the string attribute `key` on / of the checkpoint `file` by `value` and reseals it.
inline void rewrite_root_string(const std::filesystem::path& file, const char* key,
                                const std::string& value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  REQUIRE(H5Adelete(f, key) >= 0);
  // Fixed-length, as the writer stores them (never variable-length: see checkpoint.cpp).
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  H5Tset_cset(t, H5T_CSET_UTF8);
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, key, t, s, H5P_DEFAULT, H5P_DEFAULT);
  std::string text = value;
  text.resize(std::max<std::size_t>(1, value.size()), '\0');
  REQUIRE(H5Awrite(a, t, text.data()) >= 0);
  H5Aclose(a);
  H5Sclose(s);
  H5Tclose(t);
  H5Fclose(f);
  seal_file(file.string());
}

}  // namespace gouge::test
