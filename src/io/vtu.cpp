#include "io/vtu.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkErrorCode.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/error.hpp"
#include "common/files.hpp"

namespace granfv {

namespace {

// A VTK XML file is complete when it ends with its closing tag (VTK's writer can report success on
// a full disk).
bool ends_as_vtk_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) return false;
  const std::streamoff size = f.tellg();
  const std::string tag = "</VTKFile>";
  if (size < static_cast<std::streamoff>(tag.size())) return false;
  const std::streamoff tail = std::min<std::streamoff>(size, 32);
  std::string end(static_cast<std::size_t>(tail), '\0');
  f.seekg(size - tail);
  f.read(end.data(), tail);
  return f && end.find(tag) != std::string::npos;
}

}  // namespace

struct VtuWriter::Grid {
  vtkNew<vtkUnstructuredGrid> grid;
};

VtuWriter::VtuWriter(const Mesh& mesh, const ChuteProfile& chute, bool physical)
    : grid_(std::make_unique<Grid>()), n_cells_(mesh.n_cells) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const int nn = static_cast<int>(mesh.node_x.size());
  points->SetNumberOfPoints(nn);
  for (int i = 0; i < nn; ++i) {
    if (physical) {
      const auto p = chute.to_physical(mesh.node_x[i], mesh.node_y[i], mesh.node_b[i]);
      points->SetPoint(i, p[0], p[1], p[2]);
    } else {
      points->SetPoint(i, mesh.node_x[i], mesh.node_y[i], mesh.node_b[i]);
    }
  }
  vtkUnstructuredGrid* grid = grid_->grid;
  grid->SetPoints(points);
  grid->Allocate(mesh.n_cells);
  for (int c = 0; c < mesh.n_cells; ++c) {
    vtkIdType ids[3] = {mesh.cell_nodes[c][0], mesh.cell_nodes[c][1], mesh.cell_nodes[c][2]};
    grid->InsertNextCell(VTK_TRIANGLE, 3, ids);
  }
  vtkNew<vtkDoubleArray> bed;
  bed->SetName("bed");
  bed->SetNumberOfTuples(nn);
  for (int i = 0; i < nn; ++i) bed->SetValue(i, mesh.node_b[i]);
  grid->GetPointData()->AddArray(bed);
}

VtuWriter::~VtuWriter() = default;  // here, where Grid is complete

void VtuWriter::write(const std::string& path, const std::vector<CellField>& fields) const {
  vtkUnstructuredGrid* grid = grid_->grid;
  vtkCellData* data = grid->GetCellData();
  data->Initialize();  // the last file's fields out
  for (const auto& f : fields) {
    if (f.values.size() != static_cast<std::size_t>(f.components) * n_cells_)
      throw std::logic_error("VtuWriter: field " + f.name + " has the wrong size");
    vtkNew<vtkDoubleArray> a;
    a->SetName(f.name.c_str());
    a->SetNumberOfComponents(f.components);
    // the field's own memory, not a copy (save = 1: VTK does not free it); it outlives the write
    a->SetArray(const_cast<double*>(f.values.data()), static_cast<vtkIdType>(f.values.size()), 1);
    data->AddArray(a);
  }
  const std::string tmp = path + ".part";
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary
  writer->SetCompressorTypeToLZ4();  // several times faster than zlib to write; ParaView reads both
  const bool written = writer->Write() == 1;
  const unsigned long error = writer->GetErrorCode();
  data->Initialize();  // no pointers into the caller's fields stay behind
  if (!written || error != 0 || !ends_as_vtk_file(tmp)) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw RunFailure("cannot write " + tmp + ": " +
                     (error != 0 ? std::string(vtkErrorCode::GetStringFromErrorCode(error)) : std::string("the file is incomplete")) +
                     " (a full disk?); the outputs before it are complete");
  }
  commit_file(tmp, path);
}

void PvdWriter::add(double time, const std::string& vtu_file_name) {
  entries_.emplace_back(time, vtu_file_name);
  std::ostringstream s;
  s.precision(10);
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "  <Collection>\n";
  for (const auto& [t, f] : entries_) s << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << f << "\"/>\n";
  s << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(path_, s.str());
}

}  // namespace granfv
