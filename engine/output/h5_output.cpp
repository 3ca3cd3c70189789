// SPDX-License-Identifier: GPL-3.0-or-later
// HDF5 results file (time series, metadata, mesh snapshots) written with the HDF5 C API; the
// XDMF index beside it is xdmf_index.cpp's. Layout and guarantees: see h5_output.hpp.
#include "engine/output/h5_output.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <utility>

#include "engine/errors.hpp"
#include "engine/output/h5_handle.hpp"
#include "engine/output/xdmf_index.hpp"

namespace gouge {

namespace {

// Rows per chunk of a time-series dataset: 1024, fewer for wide rows so a chunk stays ~64 KiB.
hsize_t series_chunk_rows(std::size_t width) {
  constexpr hsize_t kMaxRows = 1024;
  constexpr hsize_t kChunkBytes = 64 * 1024;
  const hsize_t row_bytes = sizeof(double) * (width == 0 ? 1 : width);
  const hsize_t rows = kChunkBytes / row_bytes;
  if (rows < 1) return 1;
  return rows < kMaxRows ? rows : kMaxRows;
}

using h5::Handle;

std::string hdf5_error_detail() { return h5::error_detail(); }

std::string snapshot_name(std::size_t index) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%06zu", index);
  return buffer.data();
}

// "energy/kinetic" or "/energy/kinetic" -> "/energy/kinetic"; rejects empty, "." and ".."
// path components.
std::string normalise_dataset_name(const std::string& name) {
  const std::string out = (!name.empty() && name.front() == '/') ? name : "/" + name;
  std::size_t begin = 1;
  while (true) {
    const std::size_t end = std::min(out.find('/', begin), out.size());
    const std::string component = out.substr(begin, end - begin);
    if (component.empty() || component == "." || component == "..") {
      throw std::invalid_argument("H5Output: invalid time-series dataset name '" + name + "'");
    }
    if (end == out.size()) return out;
    begin = end + 1;
  }
}

using xdmf::Snapshot;

}  // namespace

struct H5Output::Impl {
  struct Series {
    std::string name;
    Handle dataset;
    std::size_t width = 0;  // 0 = scalar rows
  };

  std::string path;
  bool append = false;  // opened to continue a run (resume)
  std::string xdmf_path;
  std::string h5_name;  // file name the XDMF refers to
  Handle file;
  Handle meta;
  Handle time_ds;
  Handle step_ds;
  std::vector<Series> series;
  std::size_t values_per_sample = 0;
  hsize_t rows = 0;
  bool mesh_written = false;
  std::size_t nodes = 0;
  std::size_t elements = 0;
  Handle snapshots_group;
  std::vector<Snapshot> snapshots;

  [[noreturn]] void fail(const std::string& what) const {
    std::string message = "HDF5 output '" + path + "': " + what + " failed";
    const std::string detail = hdf5_error_detail();
    if (!detail.empty()) message += " (" + detail + ")";
    throw std::runtime_error(message);
  }
  void check(herr_t status, const std::string& what) const {
    if (status < 0) fail(what);
  }
  Handle checked(hid_t id, Handle::Closer closer, const std::string& what) const {
    if (id < 0) fail(what);
    return Handle(id, closer);
  }

  Handle string_type() const {
    Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, "copying the string type");
    check(H5Tset_size(type.get(), H5T_VARIABLE), "setting a variable string size");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "setting the UTF-8 character set");
    return type;
  }

  Handle open_attribute_for_write(hid_t object, const std::string& name, hid_t type) const {
    const htri_t exists = H5Aexists(object, name.c_str());
    if (exists < 0) fail("checking attribute '" + name + "'");
    if (exists > 0) check(H5Adelete(object, name.c_str()), "deleting attribute '" + name + "'");
    Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, "creating a scalar dataspace");
    return checked(H5Acreate2(object, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, "creating attribute '" + name + "'");
  }

  void write_string_attribute(hid_t object, const std::string& name,
                              const std::string& value) const {
    Handle type = string_type();
    Handle attribute = open_attribute_for_write(object, name, type.get());
    const char* text = value.c_str();
    check(H5Awrite(attribute.get(), type.get(), &text), "writing attribute '" + name + "'");
  }

  void write_double_attribute(hid_t object, const std::string& name, double value) const {
    Handle attribute = open_attribute_for_write(object, name, H5T_IEEE_F64LE);
    check(H5Awrite(attribute.get(), H5T_NATIVE_DOUBLE, &value), "writing attribute '" + name + "'");
  }

  void write_int64_attribute(hid_t object, const std::string& name, std::int64_t value) const {
    Handle attribute = open_attribute_for_write(object, name, H5T_STD_I64LE);
    check(H5Awrite(attribute.get(), H5T_NATIVE_INT64, &value), "writing attribute '" + name + "'");
  }

  // A fixed-size contiguous dataset written in one go, with its "units" attribute.
  void write_array(hid_t location, const std::string& name, hid_t file_type, hid_t memory_type,
                   std::vector<hsize_t> dims, const void* data, const std::string& units) const {
    Handle space = checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                           H5Sclose, "creating the dataspace of '" + name + "'");
    Handle dataset = checked(H5Dcreate2(location, name.c_str(), file_type, space.get(),
                                        H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                             H5Dclose, "creating dataset '" + name + "'");
    hsize_t count = 1;
    for (hsize_t d : dims) count *= d;
    if (count > 0) {
      check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
            "writing dataset '" + name + "'");
    }
    write_string_attribute(dataset.get(), "units", units);
  }

  // An empty (0 rows) chunked dataset that grows by one row per sample.
  Handle create_series_dataset(const std::string& name, hid_t file_type, std::size_t width,
                               const std::string& units) const {
    const int rank = width == 0 ? 1 : 2;
    const std::array<hsize_t, 2> dims{0, width};
    const std::array<hsize_t, 2> max_dims{H5S_UNLIMITED, width};
    const std::array<hsize_t, 2> chunk{series_chunk_rows(width), width};
    Handle space = checked(H5Screate_simple(rank, dims.data(), max_dims.data()), H5Sclose,
                           "creating the dataspace of '" + name + "'");
    Handle link_props = checked(H5Pcreate(H5P_LINK_CREATE), H5Pclose,
                                "creating link properties for '" + name + "'");
    check(H5Pset_create_intermediate_group(link_props.get(), 1),
          "enabling intermediate groups for '" + name + "'");
    Handle create_props = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose,
                                  "creating dataset properties for '" + name + "'");
    check(H5Pset_chunk(create_props.get(), rank, chunk.data()), "chunking '" + name + "'");
    Handle dataset = checked(H5Dcreate2(file.get(), name.c_str(), file_type, space.get(),
                                        link_props.get(), create_props.get(), H5P_DEFAULT),
                             H5Dclose, "creating dataset '" + name + "'");
    write_string_attribute(dataset.get(), "units", units);
    return dataset;
  }

  // Extends `dataset` to `row + 1` rows and writes row `row` from `data` (max(1, width) values).
  void write_row(hid_t dataset, hid_t memory_type, std::size_t width, hsize_t row,
                 const void* data, const std::string& name) const {
    const hsize_t columns = width == 0 ? 1 : width;
    const std::array<hsize_t, 2> new_dims{row + 1, width};
    check(H5Dset_extent(dataset, new_dims.data()), "extending '" + name + "'");
    Handle file_space = checked(H5Dget_space(dataset), H5Sclose,
                                "getting the dataspace of '" + name + "'");
    const std::array<hsize_t, 2> start{row, 0};
    const std::array<hsize_t, 2> count{1, width};
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                              count.data(), nullptr),
          "selecting a row of '" + name + "'");
    Handle memory_space = checked(H5Screate_simple(1, &columns, nullptr), H5Sclose,
                                  "creating a row dataspace");
    check(H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data),
          "writing a row of '" + name + "'");
  }

  void flush() const {
    check(H5Fflush(file.get(), H5F_SCOPE_LOCAL), "flushing the file");
  }

  // The number of rows (first dimension) of an open dataset.
  hsize_t extent_rows(hid_t dataset, const std::string& name) const {
    Handle space = checked(H5Dget_space(dataset), H5Sclose, "getting the dataspace of '" + name + "'");
    std::array<hsize_t, 2> dims{0, 0};
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 2) fail("reading the rank of '" + name + "'");
    check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), "reading the size of '" + name + "'");
    return dims[0];
  }

  // Width of an existing series dataset: 0 for (n), w for (n, w).
  std::size_t extent_width(hid_t dataset, const std::string& name) const {
    Handle space = checked(H5Dget_space(dataset), H5Sclose, "getting the dataspace of '" + name + "'");
    std::array<hsize_t, 2> dims{0, 0};
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 2) fail("reading the rank of '" + name + "'");
    check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), "reading the size of '" + name + "'");
    return rank == 1 ? 0 : static_cast<std::size_t>(dims[1]);
  }

  void shrink(hid_t dataset, std::size_t width, hsize_t new_rows, const std::string& name) const {
    const std::array<hsize_t, 2> dims{new_rows, width};
    check(H5Dset_extent(dataset, dims.data()), "truncating '" + name + "'");
  }

  // Rewrites the XDMF index beside the file from the snapshots written so far.
  void write_xdmf() const { xdmf::write(xdmf_path, h5_name, nodes, elements, snapshots); }
};

std::string xdmf_path_for(const std::string& path) {
  return std::filesystem::path(path).replace_extension(".xdmf").string();
}

H5Output::H5Output(const std::string& path, const RunMetadata& meta) : impl_(new Impl) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Impl& m = *impl_;
  m.path = path;
  const std::filesystem::path fs_path(path);
  const std::filesystem::path xdmf = xdmf_path_for(path);
  if (xdmf == fs_path) {
    throw InputError("results file '" + path + "' must not have the extension .xdmf: the XDMF "
                     "index is written beside it under that name");
  }
  m.xdmf_path = xdmf.string();
  m.h5_name = fs_path.filename().string();
  if (m.h5_name.empty()) throw InputError("results file '" + path + "' names no file");

  const std::filesystem::path parent =
      fs_path.has_parent_path() ? fs_path.parent_path() : std::filesystem::path(".");
  std::error_code error;
  if (!std::filesystem::is_directory(parent, error)) {
    throw InputError("cannot create results file '" + path + "': directory '" + parent.string() +
                     "' does not exist");
  }
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) {
    const std::string detail = hdf5_error_detail();
    throw InputError("cannot create results file '" + path + "'" +
                     (detail.empty() ? std::string() : " (" + detail + ")"));
  }
  m.file = Handle(file, H5Fclose);
  std::filesystem::remove(m.xdmf_path, error);

  m.meta = m.checked(H5Gcreate2(file, "/meta", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                     "creating group /meta");
  const hid_t g = m.meta.get();
  m.write_string_attribute(g, "version", meta.version);
  m.write_string_attribute(g, "scene_path", meta.scene_path);
  m.write_int64_attribute(g, "threads", meta.threads);
  m.write_double_attribute(g, "dt", meta.dt);
  m.write_string_attribute(g, "dt_units", "s");
  m.write_int64_attribute(g, "planned_steps", meta.planned_steps);
  m.write_string_attribute(g, "command_line", meta.command_line);

  Handle type = m.string_type();
  {
    Handle space = m.checked(H5Screate(H5S_SCALAR), H5Sclose, "creating a scalar dataspace");
    Handle scene = m.checked(H5Dcreate2(g, "scene", type.get(), space.get(), H5P_DEFAULT,
                                        H5P_DEFAULT, H5P_DEFAULT),
                             H5Dclose, "creating dataset /meta/scene");
    const char* text = meta.scene_text.c_str();
    m.check(H5Dwrite(scene.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text),
            "writing dataset /meta/scene");
    m.write_string_attribute(scene.get(), "units", "");
  }
  {
    std::vector<const char*> names;
    names.reserve(meta.systems.size());
    for (const std::string& s : meta.systems) names.push_back(s.c_str());
    m.write_array(g, "systems", type.get(), type.get(), {names.size()}, names.data(), "");
  }

  m.time_ds = m.create_series_dataset("/time", H5T_IEEE_F64LE, 0, "s");
  m.step_ds = m.create_series_dataset("/step", H5T_STD_I64LE, 0, "1");
  m.flush();
}

H5Output::H5Output(const std::string& path, Append) : impl_(new Impl) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Impl& m = *impl_;
  m.path = path;
  m.append = true;
  const std::filesystem::path fs_path(path);
  m.xdmf_path = xdmf_path_for(path);
  m.h5_name = fs_path.filename().string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(fs_path, error))
    throw InputError("results file '" + path + "' to continue does not exist");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InputError("results file '" + path + "' to continue is not an HDF5 file");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) {
    const std::string detail = hdf5_error_detail();
    throw InputError("cannot open results file '" + path + "' to continue it" +
                     (detail.empty() ? std::string() : " (" + detail + ")"));
  }
  m.file = Handle(file, H5Fclose);
  auto open = [&](const char* name, bool group) {
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0)
      throw InputError("results file '" + path + "' has no " + name + ": not a gouge results file");
    const hid_t id = group ? H5Gopen2(file, name, H5P_DEFAULT) : H5Dopen2(file, name, H5P_DEFAULT);
    return m.checked(id, group ? H5Gclose : H5Dclose, std::string("opening ") + name);
  };
  m.meta = open("/meta", true);
  m.time_ds = open("/time", false);
  m.step_ds = open("/step", false);
  m.rows = m.extent_rows(m.time_ds.get(), "/time");
  if (H5Lexists(file, "/mesh", H5P_DEFAULT) > 0) {
    Handle reference = open("/mesh/reference", false);
    Handle triangles = open("/mesh/triangles", false);
    m.nodes = m.extent_rows(reference.get(), "/mesh/reference");
    m.elements = m.extent_rows(triangles.get(), "/mesh/triangles");
    m.mesh_written = true;
  }
  if (H5Lexists(file, "/snapshots", H5P_DEFAULT) > 0) {
    m.snapshots_group = open("/snapshots", true);
    std::vector<std::string> names;
    H5Literate(
        m.snapshots_group.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
        [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
          static_cast<std::vector<std::string>*>(data)->emplace_back(name);
          return 0;
        },
        &names);
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k] != snapshot_name(k))
        throw InputError("results file '" + path + "': snapshot '" + names[k] +
                         "' is out of sequence (expected " + snapshot_name(k) + ")");
      Handle group = m.checked(H5Gopen2(m.snapshots_group.get(), names[k].c_str(), H5P_DEFAULT),
                               H5Gclose, "opening snapshot " + names[k]);
      Snapshot s{names[k], 0, 0};
      Handle time = m.checked(H5Aopen(group.get(), "time", H5P_DEFAULT), H5Aclose,
                              "opening the time of snapshot " + names[k]);
      m.check(H5Aread(time.get(), H5T_NATIVE_DOUBLE, &s.time), "reading a snapshot time");
      Handle step = m.checked(H5Aopen(group.get(), "step", H5P_DEFAULT), H5Aclose,
                              "opening the step of snapshot " + names[k]);
      m.check(H5Aread(step.get(), H5T_NATIVE_INT64, &s.step), "reading a snapshot step");
      m.snapshots.push_back(std::move(s));
    }
  }
}

H5Output::~H5Output() = default;

int H5Output::add_series(const std::string& dataset, std::size_t width, const std::string& units) {
  Impl& m = *impl_;
  if (m.rows > 0 && !m.append) {
    throw std::logic_error("H5Output: series '" + dataset + "' added after the first sample");
  }
  const std::string name = normalise_dataset_name(dataset);
  const std::string top = name.substr(1, name.find('/', 1) - 1);
  static const std::set<std::string> reserved{"meta", "mesh", "snapshots", "time", "step"};
  if (reserved.count(top) > 0) {
    throw std::invalid_argument("H5Output: time-series dataset '" + dataset +
                                "' collides with the reserved /" + top);
  }
  if (std::any_of(m.series.begin(), m.series.end(),
                  [&](const Impl::Series& s) { return s.name == name; })) {
    throw std::invalid_argument("H5Output: time-series dataset '" + dataset + "' added twice");
  }
  Impl::Series s;
  s.name = name;
  if (m.append) {
    if (H5Lexists(m.file.get(), name.c_str(), H5P_DEFAULT) <= 0)
      throw InputError("results file '" + m.path + "' has no dataset " + name +
                       ": it was not written by this scene");
    s.dataset = m.checked(H5Dopen2(m.file.get(), name.c_str(), H5P_DEFAULT), H5Dclose,
                          "opening dataset '" + name + "'");
    const std::size_t has = m.extent_width(s.dataset.get(), name);
    if (has != width)
      throw InputError("results file '" + m.path + "': dataset " + name + " has width " +
                       std::to_string(has) + ", this scene writes " + std::to_string(width));
  } else {
    s.dataset = m.create_series_dataset(name, H5T_IEEE_F64LE, width, units);
  }
  s.width = width;
  m.series.push_back(std::move(s));
  m.values_per_sample += width == 0 ? 1 : width;
  m.flush();
  return static_cast<int>(m.series.size() - 1);
}

void H5Output::append_sample(double time, std::int64_t step, std::span<const double> values) {
  Impl& m = *impl_;
  if (values.size() != m.values_per_sample) {
    throw std::invalid_argument("H5Output: sample has " + std::to_string(values.size()) +
                                " values, the registered series take " +
                                std::to_string(m.values_per_sample));
  }
  m.write_row(m.time_ds.get(), H5T_NATIVE_DOUBLE, 0, m.rows, &time, "/time");
  m.write_row(m.step_ds.get(), H5T_NATIVE_INT64, 0, m.rows, &step, "/step");
  std::size_t offset = 0;
  for (const Impl::Series& s : m.series) {
    m.write_row(s.dataset.get(), H5T_NATIVE_DOUBLE, s.width, m.rows, values.data() + offset,
                s.name);
    offset += s.width == 0 ? 1 : s.width;
  }
  ++m.rows;
  m.flush();
}

void H5Output::write_mesh(std::span<const double> x0, std::span<const double> y0,
                          std::span<const std::int32_t> triangles,
                          std::span<const std::int32_t> element_body) {
  Impl& m = *impl_;
  if (m.mesh_written) throw std::logic_error("H5Output: write_mesh called twice");
  if (x0.size() != y0.size()) {
    throw std::invalid_argument("H5Output: mesh x and y have different lengths");
  }
  if (triangles.size() % 3 != 0) {
    throw std::invalid_argument("H5Output: triangle index count is not a multiple of 3");
  }
  const std::size_t nodes = x0.size();
  const std::size_t elements = triangles.size() / 3;
  if (element_body.size() != elements) {
    throw std::invalid_argument("H5Output: element_body has " +
                                std::to_string(element_body.size()) + " entries for " +
                                std::to_string(elements) + " triangles");
  }
  for (std::int32_t index : triangles) {
    if (index < 0 || static_cast<std::size_t>(index) >= nodes) {
      throw std::invalid_argument("H5Output: triangle node index " + std::to_string(index) +
                                  " outside 0.." + std::to_string(nodes));
    }
  }
  std::vector<double> reference(2 * nodes);
  for (std::size_t i = 0; i < nodes; ++i) {
    reference[2 * i] = x0[i];
    reference[2 * i + 1] = y0[i];
  }
  Handle group = m.checked(
      H5Gcreate2(m.file.get(), "/mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
      "creating group /mesh");
  m.write_array(group.get(), "reference", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {nodes, 2},
                reference.data(), "m");
  m.write_array(group.get(), "triangles", H5T_STD_I32LE, H5T_NATIVE_INT32, {elements, 3},
                triangles.data(), "1");
  m.write_array(group.get(), "element_body", H5T_STD_I32LE, H5T_NATIVE_INT32, {elements},
                element_body.data(), "1");
  m.mesh_written = true;
  m.nodes = nodes;
  m.elements = elements;
  m.flush();
}

void H5Output::write_snapshot(double time, std::int64_t step, std::span<const double> x,
                              std::span<const double> y, std::span<const double> vx,
                              std::span<const double> vy,
                              std::span<const double> stress_xx_yy_xy) {
  Impl& m = *impl_;
  if (!m.mesh_written) throw std::logic_error("H5Output: write_snapshot before write_mesh");
  if (x.size() != m.nodes || y.size() != m.nodes || vx.size() != m.nodes ||
      vy.size() != m.nodes) {
    throw std::invalid_argument("H5Output: snapshot node arrays do not match the mesh's " +
                                std::to_string(m.nodes) + " nodes");
  }
  if (stress_xx_yy_xy.size() != 3 * m.elements) {
    throw std::invalid_argument("H5Output: snapshot stress has " +
                                std::to_string(stress_xx_yy_xy.size()) + " values, expected 3 x " +
                                std::to_string(m.elements) + " elements");
  }
  if (!m.snapshots_group.valid()) {
    m.snapshots_group = m.checked(
        H5Gcreate2(m.file.get(), "/snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
        "creating group /snapshots");
  }
  Snapshot snapshot{snapshot_name(m.snapshots.size()), time, step};
  Handle group = m.checked(H5Gcreate2(m.snapshots_group.get(), snapshot.name.c_str(), H5P_DEFAULT,
                                      H5P_DEFAULT, H5P_DEFAULT),
                           H5Gclose, "creating group /snapshots/" + snapshot.name);
  m.write_double_attribute(group.get(), "time", time);
  m.write_string_attribute(group.get(), "time_units", "s");
  m.write_int64_attribute(group.get(), "step", step);

  std::vector<double> pairs(2 * m.nodes);
  for (std::size_t i = 0; i < m.nodes; ++i) {
    pairs[2 * i] = x[i];
    pairs[2 * i + 1] = y[i];
  }
  m.write_array(group.get(), "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {m.nodes, 2},
                pairs.data(), "m");
  for (std::size_t i = 0; i < m.nodes; ++i) {
    pairs[2 * i] = vx[i];
    pairs[2 * i + 1] = vy[i];
  }
  m.write_array(group.get(), "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {m.nodes, 2},
                pairs.data(), "m/s");
  m.write_array(group.get(), "stress", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {m.elements, 3},
                stress_xx_yy_xy.data(), "Pa");
  m.flush();
  m.snapshots.push_back(std::move(snapshot));
  m.write_xdmf();
}

void H5Output::set_meta(const std::string& key, const std::string& value) {
  impl_->write_string_attribute(impl_->meta.get(), key, value);
  impl_->flush();
}

void H5Output::set_meta(const std::string& key, double value) {
  impl_->write_double_attribute(impl_->meta.get(), key, value);
  impl_->flush();
}

std::string H5Output::meta_string(const std::string& key) const {
  const Impl& m = *impl_;
  if (H5Aexists(m.meta.get(), key.c_str()) <= 0) return {};
  Handle attribute = m.checked(H5Aopen(m.meta.get(), key.c_str(), H5P_DEFAULT), H5Aclose,
                               "opening attribute '" + key + "'");
  Handle type = m.string_type();
  char* text = nullptr;
  m.check(H5Aread(attribute.get(), type.get(), &text), "reading attribute '" + key + "'");
  std::string value = text ? text : "";
  H5free_memory(text);
  return value;
}

void H5Output::remove_meta(const std::string& key) {
  Impl& m = *impl_;
  if (H5Aexists(m.meta.get(), key.c_str()) > 0)
    m.check(H5Adelete(m.meta.get(), key.c_str()), "deleting attribute '" + key + "'");
}

void H5Output::truncate(std::size_t rows, std::size_t snapshots) {
  Impl& m = *impl_;
  const hsize_t keep = rows;
  auto too_short = [&](const std::string& name, hsize_t has) {
    return InputError("results file '" + m.path + "': " + name + " has " + std::to_string(has) +
                      " rows, the checkpoint counts " + std::to_string(rows) +
                      ": the file is not the one the checkpoint was written with");
  };
  if (m.rows < keep) throw too_short("/time", m.rows);
  const hsize_t step_rows = m.extent_rows(m.step_ds.get(), "/step");
  if (step_rows < keep) throw too_short("/step", step_rows);
  for (const Impl::Series& s : m.series) {
    const hsize_t has = m.extent_rows(s.dataset.get(), s.name);
    if (has < keep) throw too_short(s.name, has);
  }
  if (m.snapshots.size() < snapshots)
    throw InputError("results file '" + m.path + "' has " + std::to_string(m.snapshots.size()) +
                     " snapshots, the checkpoint counts " + std::to_string(snapshots) +
                     ": the file is not the one the checkpoint was written with");
  m.shrink(m.time_ds.get(), 0, keep, "/time");
  m.shrink(m.step_ds.get(), 0, keep, "/step");
  for (const Impl::Series& s : m.series) m.shrink(s.dataset.get(), s.width, keep, s.name);
  m.rows = keep;
  while (m.snapshots.size() > snapshots) {
    const std::string name = m.snapshots.back().name;
    m.check(H5Ldelete(m.snapshots_group.get(), name.c_str(), H5P_DEFAULT),
            "deleting snapshot " + name);
    m.snapshots.pop_back();
  }
  m.flush();
  if (m.mesh_written) m.write_xdmf();
}

std::size_t H5Output::rows() const { return impl_->rows; }

std::size_t H5Output::snapshots() const { return impl_->snapshots.size(); }

void H5Output::sync() {
  Impl& m = *impl_;
  m.flush();
  void* handle = nullptr;
  if (H5Fget_vfd_handle(m.file.get(), H5P_DEFAULT, &handle) >= 0 && handle != nullptr)
    ::fsync(*static_cast<int*>(handle));
}

void H5Output::flush() { impl_->flush(); }

const std::string& H5Output::path() const { return impl_->path; }

}  // namespace gouge
