// VTU time series for ParaView (the README lists a run's files): one compressed binary .vtu per output time, through
// VTK's XML writer, and a .pvd collection that always lists only complete files. Every file is
// written to a temporary name and renamed.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "chute/profile.hpp"
#include "mesh/mesh.hpp"

namespace granfv {

struct CellField {
  std::string name;
  int components = 1;
  std::vector<double> values;  // components * n_cells, interleaved
};

// Writes the mesh with cell fields; point data "bed". physical: points on the bent chute
// (the chute's embedding with e = b, docs/scheme.md "Geometry"), else the flat (x, y, b) frame. The points, triangles and bed
// are built once per writer; each file adds only its fields.
// With `cells`, a piece (a distributed rank's, docs/distributed.md): only those cells (and the
// nodes they use), each field's values those cells' in their order, and the cells' indices in
// the whole mesh as the integer cell field "cell_id" (ids, where the mesh is a region's: its
// cells' numbers in the whole mesh; else the cells).
class VtuWriter {
 public:
  VtuWriter(const Mesh& mesh, const ChuteProfile& chute, bool physical, const std::vector<int>* cells = nullptr,
            const std::vector<int>* ids = nullptr);
  ~VtuWriter();
  void write(const std::string& path, const std::vector<CellField>& fields) const;

 private:
  struct Grid;
  std::unique_ptr<Grid> grid_;
  int n_cells_;                 // the whole mesh's
  bool piece_ = false;
  std::vector<int> cells_, ids_;  // a piece's: its cells, their numbers in the whole mesh
};

// The .pvtu that makes pieces written with these fields one dataset for ParaView (pieces: their
// file names, relative to the .pvtu's folder); written atomically.
void write_pvtu(const std::string& path, const std::vector<CellField>& fields, const std::vector<std::string>& pieces);

class PvdWriter {
 public:
  explicit PvdWriter(std::string path) : path_(std::move(path)) {}
  void add(double time, const std::string& vtu_file_name);  // rewrites the .pvd
  void restore(std::vector<std::pair<double, std::string>> entries) { entries_ = std::move(entries); }
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace granfv
