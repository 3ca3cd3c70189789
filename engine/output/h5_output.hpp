// SPDX-License-Identifier: GPL-3.0-or-later
// One HDF5 results file per run: time series, run metadata and mesh snapshots, with an XDMF
// index beside it (OUT.xdmf) that ParaView opens. Every dataset carries a "units" attribute.
// Not thread-safe: the engine calls it from the step loop's thread, between steps.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace gouge {

// The XDMF index written beside results file `path`: its extension replaced by .xdmf.
std::string xdmf_path_for(const std::string& path);

struct RunMetadata {
  std::string scene_path;
  std::string scene_text;
  std::string version;
  int threads = 1;
  double dt = 0;                        // s
  std::int64_t planned_steps = 0;
  std::vector<std::string> systems;     // graph nodes in run order
  std::string command_line;
};

// Layout written:
//   /meta            group, attributes: version, scene_path, threads, dt (units s), planned_steps,
//                    command_line; datasets /meta/scene (string), /meta/systems (strings)
//   /time            (n) double, units "s", one row per sample
//   /step            (n) int64
//   /<channel>       (n) or (n, width) double per added series, e.g. /energy/kinetic
//   /mesh/reference  (nodes, 2) double "m"; /mesh/triangles (elements, 3) int32;
//   /mesh/element_body (elements) int32
//   /snapshots/<k>/position (nodes, 2) "m", velocity (nodes, 2) "m/s",
//                  stress (elements, 3) "Pa" (sxx, syy, sxy); attributes time, step
// Rows are appended with chunked, extendible datasets and the file is flushed after each
// sample, so a killed run leaves a file h5py opens.
//
// A resumed run opens its results file again (the Append constructor), registers the same
// series (add_series then opens each and checks its width), and truncate()s the rows and
// snapshots written after its checkpoint, so the file continues without duplicated or missing
// rows.
class H5Output {
 public:
  struct Append {};

  // Creates (truncates) the file. Throws InputError if it cannot be created.
  H5Output(const std::string& path, const RunMetadata& meta);
  // Opens an existing results file for appending. Throws InputError if it cannot be opened as
  // a results file (no /meta, /time or /step).
  H5Output(const std::string& path, Append);
  ~H5Output();
  H5Output(const H5Output&) = delete;
  H5Output& operator=(const H5Output&) = delete;

  // Registers a time-series dataset before the first sample; width 0 = scalar per row.
  // Returns the channel index used by append(). Append mode: opens the existing dataset and
  // throws InputError if it is missing or has another width.
  int add_series(const std::string& dataset, std::size_t width, const std::string& units);

  // One sample: time and step, then every registered channel's row in registration order
  // (channel c takes max(1, width_c) values from `values`, concatenated).
  void append_sample(double time, std::int64_t step, std::span<const double> values);

  void write_mesh(std::span<const double> x0, std::span<const double> y0,
                  std::span<const std::int32_t> triangles, std::span<const std::int32_t> element_body);

  void write_snapshot(double time, std::int64_t step, std::span<const double> x,
                      std::span<const double> y, std::span<const double> vx,
                      std::span<const double> vy, std::span<const double> stress_xx_yy_xy);

  // Writes a string or double attribute on /meta (for results known at the end, e.g. wall time).
  void set_meta(const std::string& key, const std::string& value);
  void set_meta(const std::string& key, double value);

  // The string attribute `key` of /meta, "" if there is none.
  std::string meta_string(const std::string& key) const;
  void remove_meta(const std::string& key);

  // Append mode, after add_series: keeps the first `rows` samples of /time, /step and every
  // series and the first `snapshots` snapshots, dropping the rest (and rewrites the XDMF
  // index). Throws InputError if a dataset has fewer than `rows` rows or the file fewer
  // snapshots: the file is not the one the checkpoint was written with.
  void truncate(std::size_t rows, std::size_t snapshots);
  std::size_t rows() const;
  std::size_t snapshots() const;

  void flush();
  // Flushes and asks the OS to put the file on disk (fsync), e.g. before a checkpoint that
  // counts its rows.
  void sync();
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gouge
