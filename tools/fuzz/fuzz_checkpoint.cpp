// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target for the checkpoint reader: any bytes, written to a file, either read as a
// checkpoint that fits the fuzzer's world or throw InputError; anything else (a crash, a
// sanitizer report, another exception, a hang, unbounded memory) is a bug.
//
// The world the state must fit: the shape (column lengths) of the checkpoint named by the
// environment variable GOUGE_FUZZ_WORLD (a real one, made by gouge run --stop-after; it is also
// the seed), else a small synthetic world whose checkpoint the target writes with the real
// writer into the first corpus directory when that is empty. With GOUGE_FUZZ_RESEAL=1 every
// input of at least 512 bytes gets a valid seal for its bytes before it is read, so that the
// fuzzer gets past the checksum to HDF5's parser and the validation (libhdf5 is not built
// with coverage: it is found through the reader's branches). See tools/fuzz/README.md.
#include <dirent.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "engine/checkpoint/checkpoint.hpp"
#include "engine/checkpoint/seal.hpp"
#include "engine/errors.hpp"

namespace {

gouge::World* g_world = nullptr;
std::string g_file;  // where each input is written
bool g_reseal = false;
gouge::CheckpointHeader g_expected;  // the seed's: what every input must fit

// The length of dataset `name` of the (trusted) checkpoint file `f`, 0 if absent.
std::size_t length(hid_t f, const std::string& name) {
  if (H5Lexists(f, "/state", H5P_DEFAULT) <= 0) return 0;
  std::size_t n = 0;
  H5E_BEGIN_TRY {
    const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
    if (d >= 0) {
      const hid_t s = H5Dget_space(d);
      n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(s));
      H5Sclose(s);
      H5Dclose(d);
    }
  }
  H5E_END_TRY;
  return n;
}
std::vector<std::int64_t> ints(hid_t f, const std::string& name) {
  std::vector<std::int64_t> v(length(f, name));
  if (v.empty()) return v;
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}

// A world with the column lengths of the checkpoint `path`.
void shape_from(const std::string& path, gouge::World& w) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    std::fprintf(stderr, "fuzz_checkpoint: cannot open GOUGE_FUZZ_WORLD '%s'\n", path.c_str());
    std::exit(1);
  }
  const std::size_t nn = length(f, "/state/node/position_x");
  w.nodes.resize(nn);
  const char* channels[] = {"internal", "external", "contact"};
  for (std::size_t c = 0; c < gouge::kForceChannelCount; ++c)
    w.nodes.force[c].resize(length(f, std::string("/state/node/force_") + channels[c] + "_x"));
  w.nodes.work.resize(length(f, "/state/node/work"));
  const std::size_t np = length(f, "/state/pairs/a");
  std::int64_t max_element = -1, max_law = 0, max_interface = -1;
  for (auto a : ints(f, "/state/pairs/a")) max_element = std::max(max_element, a);
  for (auto b : ints(f, "/state/pairs/b")) max_element = std::max(max_element, b);
  for (auto l : ints(f, "/state/pairs/law")) max_law = std::max(max_law, l);
  for (auto i : ints(f, "/state/pairs/interface")) max_interface = std::max(max_interface, i);
  const std::size_t ne = std::max<std::size_t>(length(f, "/state/element/dissipated"),
                                                static_cast<std::size_t>(max_element + 1));
  w.elements.resize(ne);
  w.elements.dissipated.resize(length(f, "/state/element/dissipated"));
  w.constraints.start.resize(length(f, "/state/constraint/start"));
  w.tractions.start.resize(length(f, "/state/traction/start"));
  w.contact.ref_x.resize(length(f, "/state/contact/ref_x"));
  w.contact.ref_y.resize(length(f, "/state/contact/ref_y"));
  const std::size_t ni = length(f, "/state/contact/interface_force") / 2;
  w.contact.interface_force.resize(ni);
  w.interfaces.resize(std::max<std::size_t>(ni, static_cast<std::size_t>(max_interface + 1)));
  w.contact_laws.penalty.resize(static_cast<std::size_t>(max_law + 1));
  w.contact.keeps_slip = np > 0 && length(f, "/state/pairs/slip") == 6 * np;
  w.contact.buffer = 0;
  w.pairs.node_slots.offset.resize(length(f, "/state/pairs/node_slots_offset"));
  const std::size_t nr = length(f, "/state/rigid/cx");
  for (auto* c : {&w.rigid.cx, &w.rigid.cy, &w.rigid.angle, &w.rigid.vx, &w.rigid.vy,
                  &w.rigid.omega, &w.rigid.fx, &w.rigid.fy, &w.rigid.torque})
    c->resize(nr);
  H5Fclose(f);
}

// A small synthetic world (6 nodes, 4 triangles, 2 contact pairs with friction, a rigid body,
// staged constraints and tractions, an interface) and a checkpoint of it written by the writer.
std::string synthetic(gouge::World& w, const std::string& dir) {
  const std::size_t nn = 6, ne = 4, np = 2;
  w.nodes.resize(nn);
  for (auto& c : w.nodes.force) c.resize(nn, 0.5);
  w.nodes.work.assign(nn, 1e-3);
  for (std::size_t i = 0; i < nn; ++i) {
    w.nodes.position.x[i] = 0.1 * static_cast<double>(i);
    w.nodes.velocity.y[i] = -0.01 * static_cast<double>(i);
  }
  w.elements.resize(ne);
  w.elements.dissipated.assign(ne, 1e-6);
  w.constraints.start = {0.0, 1e30};
  w.tractions.start = {0.0};
  w.contact.buffer = 1e-4;
  w.contact.margin = 2e-4;
  w.contact.detections = 3;
  w.contact.last_detection_step = 8;
  w.contact.ref_x = w.nodes.position.x;
  w.contact.ref_y = w.nodes.position.y;
  w.contact.keeps_slip = true;
  w.interfaces.resize(1);
  w.contact.interface_force = {{0.0, -1.0}};
  w.contact_laws.resize(1);
  w.pairs.a = {0, 1};
  w.pairs.b = {2, 3};
  w.pairs.slip.assign(np, {1e-7, 0, 0, 0, 0, -1e-7});
  w.pairs.law = {0, 0};
  w.pairs.interface = {0, -1};
  w.pairs.b_side = {1, 0};
  w.pairs.node_slots.offset = {0, 2, 4, 6, 8, 10, 12};
  for (std::int32_t s = 0; s < 12; ++s) w.pairs.node_slots.slot.push_back(s);
  for (auto* c : {&w.rigid.cx, &w.rigid.cy, &w.rigid.angle, &w.rigid.vx, &w.rigid.vy,
                  &w.rigid.omega, &w.rigid.fx, &w.rigid.fy, &w.rigid.torque})
    c->assign(1, 0.25);
  w.clock = {10, 1e-6};
  w.energy.initial_total = 1.0;
  w.energy.kinetic = 0.5;
  w.energy.sampled_step = 9;
  gouge::RunCursor cur;
  cur.stage_begin = {0.0};
  cur.rows = 10;
  cur.snapshots = 2;
  cur.system_seconds = {0.1, 0.2, 0.3};
  gouge::CheckpointHeader h;
  h.build = "fuzz";
  h.scene_path = "<fuzz>";
  h.scene_text = "[run]\nend_time = 1\n";
  h.scene_hash = h.world_hash = "0123456789abcdef";
  h.step = 10;
  h.dt = 1e-6;
  h.time = 10 * 1e-6;
  const std::string path = dir + "/synthetic.checkpoint.h5";
  gouge::write_checkpoint(path, h, w, cur);
  return path;
}

bool empty_dir(const char* dir) {
  DIR* d = opendir(dir);
  if (!d) return false;
  bool empty = true;
  while (const dirent* e = readdir(d))
    if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0) empty = false;
  closedir(d);
  return empty;
}

}  // namespace

// The seed must read cleanly into the world, or every input would stop at the first column.
void check_seed(const std::string& path, gouge::World& w) {
  try {
    g_expected = gouge::read_checkpoint_header(path);
    gouge::RunCursor cur;
    (void)gouge::read_checkpoint(path, g_expected, w, cur, true);
  } catch (const gouge::InputError& e) {
    std::fprintf(stderr, "fuzz_checkpoint: the seed does not read into its world: %s\n", e.what());
    std::exit(1);
  }
}

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  static gouge::World world;
  g_world = &world;
  g_reseal = std::getenv("GOUGE_FUZZ_RESEAL") && std::string(std::getenv("GOUGE_FUZZ_RESEAL")) == "1";
  const char* tmp = std::getenv("TMPDIR");
  g_file = std::string(tmp ? tmp : "/tmp") + "/gouge_fuzz_checkpoint." + std::to_string(getpid()) + ".h5";
  if (const char* seed = std::getenv("GOUGE_FUZZ_WORLD")) {
    shape_from(seed, world);
    check_seed(seed, world);
    return 0;
  }
  // The first corpus directory, if empty, gets the synthetic world's checkpoint as a seed.
  const char* corpus = nullptr;
  for (int i = 1; i < *argc; ++i)
    if ((*argv)[i][0] != '-') {
      corpus = (*argv)[i];
      break;
    }
  const bool seed_corpus = corpus != nullptr && empty_dir(corpus);
  const std::string path = synthetic(world, seed_corpus ? corpus : std::string(tmp ? tmp : "/tmp"));
  check_seed(path, world);
  if (!seed_corpus) std::remove(path.c_str());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (g_reseal && size >= gouge::kSealBytes)
    bytes.replace(0, gouge::kSealBytes,
                  gouge::seal_block(size, gouge::xxh64(data + gouge::kSealBytes, size - gouge::kSealBytes)));
  {
    std::ofstream out(g_file, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  // One read, as gouge resume's second one: the seal, the header (which must fit the seed's
  // scene and world; any build), the state and its validation.
  try {
    gouge::RunCursor cur;
    (void)gouge::read_checkpoint(g_file, g_expected, *g_world, cur, true);
  } catch (const gouge::InputError&) {
  }
  return 0;
}
