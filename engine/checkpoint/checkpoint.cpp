// SPDX-License-Identifier: GPL-3.0-or-later
// Checkpoint files with the HDF5 C API. One list of the world's evolving state
// (visit_world_state) drives both the writer and the reader, so the two cannot drift apart.
//
// Layout: a 512-byte user block, the seal (seal.hpp: magic line, length, XXH64 of the rest),
// then HDF5: attributes on / (format, build, scene_path, scene_hash, world_hash, results_path,
// step, time, dt, threads); /header/{scene_text, overrides}; /state/... one 1-D dataset per
// column or scalar of the world (names as in visit_world_state); /run/... the cursor.
// The reader checks the seal on the bytes it read, has HDF5 parse those bytes from memory,
// then checks what a checksum cannot (validate_state): every floating value finite where the
// run keeps it finite, sizes that fit the scene's world, indices and counts in range.
#include "engine/checkpoint/checkpoint.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "engine/checkpoint/seal.hpp"
#include "engine/checkpoint/validate.hpp"
#include "engine/errors.hpp"
#include "engine/input_file.hpp"
#include "engine/output/h5_handle.hpp"

namespace gouge {

namespace {

namespace fs = std::filesystem;
using h5::Handle;

constexpr const char* kFormat = kSealMagic;  // also the format attribute on /

template <class T>
struct H5Of;
template <> struct H5Of<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
};
template <> struct H5Of<std::int64_t> {
  static hid_t memory() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
};
template <> struct H5Of<std::int32_t> {
  static hid_t memory() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
};
template <> struct H5Of<std::int16_t> {
  static hid_t memory() { return H5T_NATIVE_INT16; }
  static hid_t file() { return H5T_STD_I16LE; }
};
template <> struct H5Of<std::int8_t> {
  static hid_t memory() { return H5T_NATIVE_INT8; }
  static hid_t file() { return H5T_STD_I8LE; }
};
template <> struct H5Of<std::uint8_t> {
  static hid_t memory() { return H5T_NATIVE_UINT8; }
  static hid_t file() { return H5T_STD_U8LE; }
};

// The element type of a column: T for std::vector<T>, double for std::vector<array<double, N>>.
template <class T>
struct ColumnOf {
  using Scalar = T;
  static constexpr std::size_t width = 1;
};
template <std::size_t N>
struct ColumnOf<std::array<double, N>> {
  using Scalar = double;
  static constexpr std::size_t width = N;
};

// Every piece of the world that changes during a run, with its name in /state. `fixed` columns
// have the size the freshly built world gives them (optional columns may be empty);
// `variable` ones (the contact pairs) take the size stored. What is not here is either fixed
// by the scene (reference mesh, masses, material constants, tables) or scratch that every step
// overwrites before reading it: element and pair force slots, the guards (never tripped at a
// checkpoint), the systems' block sums and search grids, and the probe and sensor samples
// (recomputed on each sample step). No random numbers are drawn after the scene is built.
template <class W, class V>
void visit_world_state(W& w, V& v) {
  v.scalar("clock/step", w.clock.step);
  auto& n = w.nodes;
  v.fixed("node/position_x", n.position.x);
  v.fixed("node/position_y", n.position.y);
  v.fixed("node/velocity_x", n.velocity.x);
  v.fixed("node/velocity_y", n.velocity.y);
  // Force columns are rewritten by their systems every step; kept so a system that runs at a
  // cadence (and leaves its column standing between runs) continues exactly too.
  for (std::size_t c = 0; c < kForceChannelCount; ++c) {
    // "node.force_internal" -> "node/force_internal"
    const std::string_view resource = kForceChannelResource[c];
    const std::string name = "node/" + std::string(resource.substr(resource.find('.') + 1));
    v.fixed(name + "_x", n.force[c].x);
    v.fixed(name + "_y", n.force[c].y);
  }
  v.fixed("node/work", n.work);
  v.fixed("element/dissipated", w.elements.dissipated);
  v.fixed("constraint/start", w.constraints.start);
  v.fixed("traction/start", w.tractions.start);
  auto& e = w.energy;
  v.scalar("energy/kinetic", e.kinetic);
  v.scalar("energy/strain", e.strain);
  v.scalar("energy/external_work", e.external_work);
  v.scalar("energy/viscous", e.viscous);
  v.scalar("energy/contact", e.contact);
  v.scalar("energy/friction", e.friction);
  v.scalar("energy/initial_total", e.initial_total);
  v.scalar("energy/work_start", e.work_start);
  v.scalar("energy/sampled_step", e.sampled_step);
  auto& c = w.contact;
  v.scalar("contact/margin", c.margin);
  v.scalar("contact/detection_speed", c.detection_speed);
  v.fixed("contact/ref_x", c.ref_x);
  v.fixed("contact/ref_y", c.ref_y);
  v.scalar("contact/detections", c.detections);
  v.scalar("contact/late_detections", c.late_detections);
  v.scalar("contact/last_detection_step", c.last_detection_step);
  v.scalar("contact/friction_dissipated", c.friction_dissipated);
  v.fixed("contact/interface_force", c.interface_force);
  auto& p = w.pairs;
  v.variable("pairs/a", p.a);
  v.variable("pairs/b", p.b);
  v.variable("pairs/slip", p.slip);
  v.variable("pairs/law", p.law);
  v.variable("pairs/interface", p.interface);
  v.variable("pairs/b_side", p.b_side);
  v.fixed("pairs/node_slots_offset", p.node_slots.offset);
  v.variable("pairs/node_slots", p.node_slots.slot);
  // Rigid bodies: their motion at step n and the wrench (rigid_motion reads it next step).
  auto& r = w.rigid;
  v.fixed("rigid/cx", r.cx);
  v.fixed("rigid/cy", r.cy);
  v.fixed("rigid/angle", r.angle);
  v.fixed("rigid/vx", r.vx);
  v.fixed("rigid/vy", r.vy);
  v.fixed("rigid/omega", r.omega);
  v.fixed("rigid/fx", r.fx);
  v.fixed("rigid/fy", r.fy);
  v.fixed("rigid/torque", r.torque);
  v.scalar("drag/rate", w.drag.rate);  // the current stage's
  // The guards' running worst values, so a resumed run reports the worst over the whole run.
  // (The trip fields are not kept: a run whose guard tripped has stopped.)
  auto& g = w.guard;
  v.scalar("guards/max_speed_seen", g.max_speed_seen);
  v.scalar("guards/worst_penetration", g.worst_penetration);
  v.scalar("guards/worst_penetration_depth", g.worst_penetration_depth);
  v.scalar("guards/worst_penetration_step", g.worst_penetration_step);
  v.scalar("guards/worst_penetration_element_a", g.worst_penetration_elements[0]);
  v.scalar("guards/worst_penetration_element_b", g.worst_penetration_elements[1]);
  v.scalar("guards/smallest_step_ratio", g.smallest_step_ratio);
}

template <class C, class V>
void visit_cursor(C& c, V& v) {
  v.scalar("stage", c.stage);
  v.scalar("stage_first_step", c.stage_first_step);
  v.scalar("stage_ke_max", c.stage_ke_max);
  v.variable("stage_begin", c.stage_begin);
  v.scalar("rows", c.rows);
  v.scalar("snapshots", c.snapshots);
  v.scalar("worst_residual", c.worst_residual);
  v.scalar("energy_scale", c.energy_scale);
  v.scalar("wall_seconds", c.wall_seconds);
  v.variable("system_seconds", c.system_seconds);
}

// Common HDF5 plumbing of the writer and the reader; failures name the file.
struct File {
  std::string path;
  Handle file;

  [[noreturn]] void io_fail(const std::string& what) const {
    const std::string detail = h5::error_detail();
    throw std::runtime_error("checkpoint " + quote_cut(path) + ": " + what + " failed" +
                             (detail.empty() ? std::string() : " (" + detail + ")"));
  }
  [[noreturn]] void bad(const std::string& what) const {
    throw InputError("checkpoint " + quote_cut(path) + ": " + what);
  }
  // A fixed-length string type of `size` bytes. Strings are stored fixed-length (attributes)
  // or as bytes (datasets), never variable-length: those live in HDF5's global heap, whose
  // reader libhdf5 1.10 loops forever on in some edited files (found by fuzz_checkpoint).
  Handle string_type(std::size_t size) const {
    Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!t.valid() || H5Tset_size(t.get(), std::max<std::size_t>(1, size)) < 0 ||
        H5Tset_strpad(t.get(), H5T_STR_NULLPAD) < 0 || H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0)
      io_fail("making the string type");
    return t;
  }
};

struct Writer : File {
  hid_t group = H5I_INVALID_HID;  // where datasets go

  Handle make_group(const char* name) {
    Handle lp(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(lp.get(), 1);
    Handle g(H5Gcreate2(file.get(), name, lp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) io_fail(std::string("creating group ") + name);
    return g;
  }

  template <class T>
  void write(const std::string& name, const T* data, std::size_t count) {
    const hsize_t dims = count;
    Handle space(H5Screate_simple(1, &dims, nullptr), H5Sclose);
    Handle lp(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(lp.get(), 1);
    Handle ds(H5Dcreate2(group, name.c_str(), H5Of<T>::file(), space.get(), lp.get(), H5P_DEFAULT,
                         H5P_DEFAULT),
              H5Dclose);
    if (!ds.valid()) io_fail("creating dataset " + name);
    if (count > 0 && H5Dwrite(ds.get(), H5Of<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
      io_fail("writing dataset " + name);
  }
  template <class T>
  void scalar(const std::string& name, const T& x) { write(name, &x, 1); }
  template <class T>
  void fixed(const std::string& name, const std::vector<T>& v) {
    using S = typename ColumnOf<T>::Scalar;
    write(name, reinterpret_cast<const S*>(v.data()), v.size() * ColumnOf<T>::width);
  }
  template <class T>
  void variable(const std::string& name, const std::vector<T>& v) { fixed(name, v); }

  void attribute(const char* name, const std::string& value) {
    Handle type = string_type(value.size());
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(file.get(), name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
    std::string text = value;
    text.resize(std::max<std::size_t>(1, value.size()), '\0');
    if (!a.valid() || H5Awrite(a.get(), type.get(), text.data()) < 0)
      io_fail(std::string("writing attribute ") + name);
  }
  template <class T>
  void attribute(const char* name, T value) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(file.get(), name, H5Of<T>::file(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
             H5Aclose);
    if (!a.valid() || H5Awrite(a.get(), H5Of<T>::memory(), &value) < 0)
      io_fail(std::string("writing attribute ") + name);
  }
  // A list of strings as one byte dataset, each string followed by a NUL.
  void strings(const char* name, const std::vector<std::string>& values) {
    std::string joined;
    for (const auto& v : values) joined += v + '\0';
    write(name, reinterpret_cast<const std::uint8_t*>(joined.data()), joined.size());
  }
};

struct Reader : File {
  hid_t group = H5I_INVALID_HID;
  std::string where;  // the group's name and a slash, for messages

  Handle open_group(const char* name) const {
    if (H5Lexists(file.get(), name, H5P_DEFAULT) <= 0) bad(std::string("has no group ") + name);
    Handle g(H5Gopen2(file.get(), name, H5P_DEFAULT), H5Gclose);
    if (!g.valid()) bad(std::string("cannot open group ") + name);
    return g;
  }

  // Opens `name` and checks it is 1-D of type T; returns its length. Its stored bytes must
  // cover the length, so a corrupt size cannot make the reader allocate beyond the file.
  template <class T>
  std::pair<Handle, std::size_t> open(const std::string& name) const {
    // Each level must exist before the next is looked up (HDF5 fails on a missing one).
    for (std::size_t s = name.find('/'); s != std::string::npos; s = name.find('/', s + 1))
      if (H5Lexists(group, name.substr(0, s).c_str(), H5P_DEFAULT) <= 0)
        bad("has no group " + where + name.substr(0, s));
    if (H5Lexists(group, name.c_str(), H5P_DEFAULT) <= 0) bad("has no dataset " + where + name);
    Handle ds(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.valid()) bad("cannot open dataset " + where + name);
    Handle type(H5Dget_type(ds.get()), H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != H5Tget_class(H5Of<T>::file()) ||
        H5Tget_size(type.get()) != sizeof(T) ||
        (std::is_integral_v<T> && H5Tget_sign(type.get()) != H5Tget_sign(H5Of<T>::file())))
      bad("dataset " + where + name + " has the wrong type");
    Handle space(H5Dget_space(ds.get()), H5Sclose);
    hsize_t dims = 0;
    if (!space.valid() || H5Sget_simple_extent_ndims(space.get()) != 1 ||
        H5Sget_simple_extent_dims(space.get(), &dims, nullptr) < 0)
      bad("dataset " + where + name + " is not a 1-D array");
    if (dims > (hsize_t{1} << 34) || H5Dget_storage_size(ds.get()) < dims * sizeof(T))
      bad("dataset " + where + name + " is truncated or corrupt (" + std::to_string(dims) + " values)");
    return {std::move(ds), static_cast<std::size_t>(dims)};
  }

  template <class T>
  void read_into(const Handle& ds, const std::string& name, T* data, std::size_t count) const {
    if (count > 0 && H5Dread(ds.get(), H5Of<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
      bad("cannot read dataset " + where + name);
    if constexpr (std::is_floating_point_v<T>) check_finite(name, data, count);
  }
  // Every floating value is finite, but for the few the run keeps non-finite on purpose: the
  // energy reference before the first sample (NaN), a staged load's start before its stage
  // and the guards' smallest step ratio before the first check (+infinity).
  void check_finite(const std::string& name, const double* v, std::size_t n) const {
    const std::string full = where + name;
    const bool nan_ok = full == "/state/energy/initial_total";
    const bool inf_ok = full == "/state/constraint/start" || full == "/state/traction/start" ||
                        full == "/state/guards/smallest_step_ratio";
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(v[i]) || (nan_ok && std::isnan(v[i])) ||
          (inf_ok && std::isinf(v[i]) && v[i] > 0))
        continue;
      bad("dataset " + full + " holds " + (std::isnan(v[i]) ? "NaN" : v[i] > 0 ? "+inf" : "-inf") +
          (n > 1 ? " at index " + std::to_string(i) : std::string()) +
          ": not a state a run can continue from (the file is corrupt)");
    }
  }
  template <class T>
  void scalar(const std::string& name, T& x) const {
    auto [ds, n] = open<T>(name);
    if (n != 1) bad("dataset " + where + name + " has " + std::to_string(n) + " values, expected 1");
    read_into(ds, name, &x, 1);
  }
  template <class T>
  void fixed(const std::string& name, std::vector<T>& v) const {
    using S = typename ColumnOf<T>::Scalar;
    constexpr std::size_t k = ColumnOf<T>::width;
    auto [ds, n] = open<S>(name);
    if (n != v.size() * k)
      bad("dataset " + where + name + " has " + std::to_string(n) + " values, the scene's world has " +
          std::to_string(v.size() * k) + ": it was written for another scene");
    read_into(ds, name, reinterpret_cast<S*>(v.data()), n);
  }
  template <class T>
  void variable(const std::string& name, std::vector<T>& v) const {
    using S = typename ColumnOf<T>::Scalar;
    constexpr std::size_t k = ColumnOf<T>::width;
    auto [ds, n] = open<S>(name);
    if (n % k != 0) bad("dataset " + where + name + " has " + std::to_string(n) + " values, not rows of " + std::to_string(k));
    v.resize(n / k);
    read_into(ds, name, reinterpret_cast<S*>(v.data()), n);
  }

  // A scalar attribute of the class and size of `want` (checked before HDF5 converts it).
  Handle open_attribute(const char* name, H5T_class_t cls, std::size_t size, bool exact) const {
    if (H5Aexists(file.get(), name) <= 0) bad(std::string("has no attribute ") + name);
    Handle a(H5Aopen(file.get(), name, H5P_DEFAULT), H5Aclose);
    if (!a.valid()) bad(std::string("cannot open attribute ") + name);
    Handle ftype(H5Aget_type(a.get()), H5Tclose);
    Handle space(H5Aget_space(a.get()), H5Sclose);
    if (!ftype.valid() || !space.valid() || H5Tget_class(ftype.get()) != cls ||
        (cls == H5T_STRING && H5Tis_variable_str(ftype.get()) != 0) ||
        (exact ? H5Tget_size(ftype.get()) != size : H5Tget_size(ftype.get()) > size) ||
        H5Sget_simple_extent_npoints(space.get()) != 1)
      bad(std::string("attribute ") + name + " has the wrong type");
    return a;
  }
  std::string attribute(const char* name) const {
    Handle a = open_attribute(name, H5T_STRING, 1 << 16, false);
    Handle ftype(H5Aget_type(a.get()), H5Tclose);
    const std::size_t size = H5Tget_size(ftype.get());
    Handle type = string_type(size);
    std::string s(size, '\0');
    if (H5Aread(a.get(), type.get(), s.data()) < 0) bad(std::string("cannot read attribute ") + name);
    s.resize(std::strlen(s.c_str()));
    return s;
  }
  template <class T>
  T number(const char* name) const {
    Handle a = open_attribute(name, H5Tget_class(H5Of<T>::file()), sizeof(T), true);
    T value{};
    if (H5Aread(a.get(), H5Of<T>::memory(), &value) < 0)
      bad(std::string("cannot read attribute ") + name);
    return value;
  }
  // A list of at most `max` strings stored by Writer::strings.
  std::vector<std::string> strings(const char* name, std::size_t max) const {
    auto [ds, n] = open<std::uint8_t>(name);
    std::string joined(n, '\0');
    read_into(ds, name, reinterpret_cast<std::uint8_t*>(joined.data()), n);
    if (!joined.empty() && joined.back() != '\0')
      bad("dataset " + where + name + " is not a list of NUL-terminated strings");
    std::vector<std::string> out;
    for (std::size_t b = 0; b < joined.size();) {
      const std::size_t e = joined.find('\0', b);
      out.push_back(joined.substr(b, e - b));
      b = e + 1;
      if (out.size() > max)
        bad("dataset " + where + name + " holds more than " + std::to_string(max) + " strings");
    }
    return out;
  }
};

void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) throw std::runtime_error("checkpoint: cannot open '" + path + "' to sync it");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0 && !directory) throw std::runtime_error("checkpoint: fsync of '" + path + "' failed");
}

}  // namespace

void write_checkpoint(const std::string& path, const CheckpointHeader& header, const World& world,
                      const RunCursor& cursor) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const std::string tmp = path + ".tmp";
  {
    Writer w;
    w.path = tmp;
    // Room for the seal before the HDF5 superblock (filled in once the file is closed).
    Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    if (!fcpl.valid() || H5Pset_userblock(fcpl.get(), kSealBytes) < 0)
      w.io_fail("setting the user block");
    w.file = Handle(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose);
    if (!w.file.valid()) w.io_fail("creating the file");
    w.attribute("format", std::string(kFormat));
    w.attribute("build", header.build);
    w.attribute("scene_path", header.scene_path);
    w.attribute("scene_hash", header.scene_hash);
    w.attribute("world_hash", header.world_hash);
    w.attribute("results_path", header.results_path);
    w.attribute<std::int64_t>("step", header.step);
    w.attribute<double>("time", header.time);
    w.attribute<double>("dt", header.dt);
    w.attribute<std::int64_t>("threads", header.threads);
    {
      Handle g = w.make_group("/header");
      w.group = g.get();
      w.strings("scene_text", {header.scene_text});
      w.strings("overrides", header.overrides);
    }
    {
      Handle g = w.make_group("/state");
      w.group = g.get();
      visit_world_state(world, w);
    }
    {
      Handle g = w.make_group("/run");
      w.group = g.get();
      visit_cursor(cursor, w);
    }
    if (H5Fflush(w.file.get(), H5F_SCOPE_GLOBAL) < 0) w.io_fail("flushing");
    w.file.reset();
  }
  seal_file(tmp);
  fsync_path(tmp, false);
  std::error_code ec;
  if (fs::exists(path, ec)) {
    // Keep the current checkpoint as the previous one. A hard link keeps `path` in place until
    // the rename below replaces it, so there is always a complete checkpoint under `path`.
    const std::string prev = previous_checkpoint_path(path);
    fs::remove(prev, ec);
    if (::link(path.c_str(), prev.c_str()) != 0) fs::rename(path, prev, ec);
  }
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("checkpoint: cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  fsync_path(dir.string(), true);
}

namespace {

// HDF5 opens the bytes whose seal was checked, from memory: the file is read once, and what
// HDF5 parses is what was checked (not a file that may have changed since).
Reader open_image(const std::string& path, const std::vector<unsigned char>& bytes) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Reader r;
  r.path = path;
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid() || H5Pset_fapl_core(fapl.get(), 1 << 20, 0) < 0 ||
      H5Pset_file_image(fapl.get(), const_cast<unsigned char*>(bytes.data()), bytes.size()) < 0)
    r.io_fail("preparing to read");
  r.file = Handle(H5Fopen("checkpoint image", H5F_ACC_RDONLY, fapl.get()), H5Fclose);
  if (!r.file.valid()) r.bad("cannot be opened as HDF5 (" + h5::error_detail() + ")");
  if (H5Aexists(r.file.get(), "format") <= 0 || r.attribute("format") != kFormat)
    r.bad("is not a gouge checkpoint (format '" + std::string(kFormat) + "')");
  return r;
}

CheckpointHeader read_header(Reader& r) {
  CheckpointHeader h;
  h.build = r.attribute("build");
  h.scene_path = r.attribute("scene_path");
  h.scene_hash = r.attribute("scene_hash");
  h.world_hash = r.attribute("world_hash");
  h.results_path = r.attribute("results_path");
  h.step = r.number<std::int64_t>("step");
  h.time = r.number<double>("time");
  h.dt = r.number<double>("dt");
  const auto threads = r.number<std::int64_t>("threads");
  if (threads < 0 || threads > (1 << 20)) r.bad("its thread count " + std::to_string(threads) + " is out of range");
  h.threads = static_cast<int>(threads);
  Handle g = r.open_group("/header");
  r.group = g.get();
  r.where = "/header/";
  const auto text = r.strings("scene_text", 1);
  if (text.size() != 1) r.bad("has no scene text");
  h.scene_text = text[0];
  h.overrides = r.strings("overrides", 100000);
  check_header(r.path, h);
  return h;
}

}  // namespace

CheckpointHeader read_checkpoint_header(const std::string& path) {
  const std::vector<unsigned char> bytes = read_sealed(path);
  Reader r = open_image(path, bytes);
  return read_header(r);
}

bool check_checkpoint_fits(const std::string& path, const CheckpointHeader& h,
                           const CheckpointHeader& expected, bool allow_other_build) {
  File r;
  r.path = path;
  const bool other_build = h.build != expected.build;
  if (other_build && !allow_other_build)
    r.bad("was written by gouge " + cut(h.build, 120) + ", this is gouge " + expected.build +
          ": a bitwise continuation needs the build that wrote it (or start the run again, or "
          "continue it, not bitwise, with gouge resume --allow-other-build)");
  if (h.scene_hash != expected.scene_hash) {
    auto list = [](const std::vector<std::string>& o) {
      std::string s;
      for (const auto& x : o) s += " --set " + x;
      return s.empty() ? std::string(" (no --set)") : cut(s, 400);
    };
    r.bad("was written for scene " + quote_cut(h.scene_path) + list(h.overrides) + " (hash " +
          cut(h.scene_hash, 40) + "); the scene given, " + quote_cut(expected.scene_path) +
          list(expected.overrides) + ", hashes to " + expected.scene_hash +
          ": resume only with the same scene text and overrides");
  }
  if (!expected.world_hash.empty() && (h.dt != expected.dt || h.world_hash != expected.world_hash))
    r.bad("the scene now builds a different world (fingerprint " + expected.world_hash +
          ", checkpoint " + cut(h.world_hash, 40) + "): has a mesh file it reads changed?" +
          (other_build ? " (or does this build, not the one that wrote it, build it differently?)"
                       : ""));
  return other_build;
}

CheckpointHeader read_checkpoint(const std::string& path, const CheckpointHeader& expected,
                                 World& world, RunCursor& cursor, bool allow_other_build) {
  const std::vector<unsigned char> bytes = read_sealed(path);
  Reader r = open_image(path, bytes);
  const CheckpointHeader h = read_header(r);
  check_checkpoint_fits(path, h, expected, allow_other_build);
  {
    Handle g = r.open_group("/state");
    r.group = g.get();
    r.where = "/state/";
    visit_world_state(world, r);
  }
  {
    Handle g = r.open_group("/run");
    r.group = g.get();
    r.where = "/run/";
    visit_cursor(cursor, r);
  }
  check_state(path, h, world, cursor);
  return h;
}

}  // namespace gouge
