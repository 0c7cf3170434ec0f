#pragma once
// VTK XML files for ParaView: particles as PolyData (.vtp), the fluid grid as RectilinearGrid
// (.vtr), and time series as collections (.pvd). ASCII, every number in the shortest text that
// reads back to the identical double. Each file is written whole and atomically
// (io/atomic_file.hpp), so ParaView never opens a half-written step of a running simulation.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/real.hpp"

namespace afloc::io {

/// A named data array: n tuples of `components` values, interleaved (x0 y0 z0 x1 y1 z1 ... for 3).
/// The writer does not own data; it reads n * components values.
struct PointArray {
  std::string name;
  int components;
  const Real* data;
};

/// Particles at (x[i], y[i], z), i < n, as PolyData with one vertex per point so they render.
/// arrays: per-point Float64 arrays ("radius", "velocity" with 3 components, ...);
/// int_arrays: per-point Int32 arrays (name, n values), e.g. ("body_id", ids).
/// InputError if path cannot be written; std::invalid_argument on an empty name or components < 1.
void write_vtp_points(const std::string& path, std::size_t n, const Real* x, const Real* y, Real z,
                      const std::vector<PointArray>& arrays,
                      const std::vector<std::pair<std::string, const int*>>& int_arrays);

/// A rectilinear grid of nx = x_nodes.size() - 1 by ny = y_nodes.size() - 1 cells in the plane z = 0
/// (one layer: z extent 0..0), with cell data; cell (i, j) is at index i + nx * j (i fastest), each
/// array holds nx * ny * components values. Node coordinates must be increasing, at least 2 per axis.
void write_vtr_cells(const std::string& path, const std::vector<Real>& x_nodes, const std::vector<Real>& y_nodes,
                     const std::vector<PointArray>& cell_arrays);

/// A .pvd collection (time series) that is valid after every add: ParaView can open it while the run goes on.
class PvdCollection {
 public:
  /// Writes an empty collection at path right away (an existing file is replaced).
  explicit PvdCollection(const std::string& path);
  /// Adds one dataset at time_s; relative_file is relative to the folder of the .pvd
  /// (e.g. "particles/particles_000010.vtp"). Rewrites the whole file atomically.
  void add(Real time_s, const std::string& relative_file);
  /// Number of datasets so far.
  std::size_t size() const { return entries_.size(); }
  /// The datasets so far (time, file), for checkpoints.
  const std::vector<std::pair<Real, std::string>>& entries() const { return entries_; }
  /// Replaces the datasets (restart) and rewrites the file.
  void restore(std::vector<std::pair<Real, std::string>> entries) {
    entries_ = std::move(entries);
    write();
  }

 private:
  void write() const;

  std::string path_;
  std::vector<std::pair<Real, std::string>> entries_;
};

/// Text with &, <, >, " and ' replaced by XML entities (for attribute values).
std::string xml_escape(const std::string& text);

}  // namespace afloc::io
