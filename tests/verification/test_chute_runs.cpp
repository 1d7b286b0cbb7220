// Whole runs on the Darmstadt chute: from the scene file to the VTU files.
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkTriangle.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/simulation.hpp"
#include "io/scene.hpp"
#include "../unit/test_support.hpp"

using namespace granfv;

TEST(ChuteRun, CapComesToCompleteRestOnTheRunoutAndStays) {
  Scene sc = read_scene(test::source_path("tests/data/cap_on_plain_chute.toml"));
  RunOptions opt;
  opt.output_directory = test::fresh_dir("cap_rest");
  opt.quiet = true;
  const RunSummary sum = run_scene(sc, opt);
  EXPECT_LT(std::abs(sum.relative_mass_error), 1e-12);
  EXPECT_EQ(sum.mass_outflow, 0.0);  // nothing reaches the outflow end
  // read the last two outputs (2.5 s and 3.0 s): speed exactly zero everywhere, h unchanged
  auto read = [&](int k) {
    std::ostringstream f;
    f << opt.output_directory << "/cap_on_plain_chute_" << std::setw(4) << std::setfill('0') << k << ".vtu";
    vtkNew<vtkXMLUnstructuredGridReader> r;
    r->SetFileName(f.str().c_str());
    r->Update();
    vtkSmartPointer<vtkUnstructuredGrid> g = r->GetOutput();
    return g;
  };
  auto a = read(5), b = read(6);
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
  vtkDataArray* speed = b->GetCellData()->GetArray("speed");
  vtkDataArray* ha = a->GetCellData()->GetArray("h");
  vtkDataArray* hb = b->GetCellData()->GetArray("h");
  vtkDataArray* rest = b->GetCellData()->GetArray("at_rest");
  ASSERT_TRUE(speed && ha && hb && rest);
  double xmin_wet = INFINITY, total = 0, below_incline = 0;
  const double deg = M_PI / 180, k = 40 * deg / 0.1465;
  const double incline_end_X = 0.9335 * std::cos(40 * deg);
  for (vtkIdType c = 0; c < b->GetNumberOfCells(); ++c) {
    double q[3][3];
    for (int i = 0; i < 3; ++i) b->GetPoint(b->GetCell(c)->GetPointId(i), q[i]);
    const double m = hb->GetTuple1(c) * vtkTriangle::TriangleArea(q[0], q[1], q[2]);
    total += m;
    if (q[0][0] > incline_end_X) below_incline += m;
    ASSERT_EQ(speed->GetTuple1(c), 0.0) << "cell " << c;
    ASSERT_EQ(ha->GetTuple1(c), hb->GetTuple1(c)) << "cell " << c;
    if (hb->GetTuple1(c) > 1e-3) {
      double p[3];
      b->GetPoint(b->GetCell(c)->GetPointId(0), p);
      xmin_wet = std::min(xmin_wet, p[0]);
    }
  }
  // all but the thin film left below the dry depth (numerics.dry_depth) has left the incline
  EXPECT_GT(below_incline / total, 0.995);
  // the deposit lies on the runout: physical X of the runout start is 0.9335 cos 40 + arc
  const double runout_X = 0.9335 * std::cos(40 * deg) + std::sin(40 * deg) / k;
  EXPECT_GT(xmin_wet, runout_X - 0.1);
}

TEST(ChuteRun, VtuSeriesHasTheFieldsTheMassAndThePhysicalGeometry) {
  Scene sc = read_scene(test::source_path("tests/data/cap_on_plain_chute.toml"));
  sc.end_time = 0.4;
  sc.output_interval = 0.2;
  RunOptions opt;
  opt.output_directory = test::fresh_dir("vtu");
  opt.quiet = true;
  const RunSummary sum = run_scene(sc, opt);
  EXPECT_EQ(sum.outputs_written, 3);
  std::ifstream pvd(sum.pvd);
  std::stringstream text;
  text << pvd.rdbuf();
  for (const char* f : {"cap_on_plain_chute_0000.vtu", "cap_on_plain_chute_0002.vtu", "timestep=\"0.4\""})
    EXPECT_NE(text.str().find(f), std::string::npos) << f;
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName((opt.output_directory + "/cap_on_plain_chute_0002.vtu").c_str());
  r->Update();
  vtkUnstructuredGrid* g = r->GetOutput();
  for (const char* name : {"h", "velocity", "speed", "bed", "surface", "at_rest", "h_max", "speed_max"})
    EXPECT_NE(g->GetCellData()->GetArray(name), nullptr) << name;
  EXPECT_EQ(g->GetCellData()->GetArray("velocity")->GetNumberOfComponents(), 3);
  // mass: sum of h times the physical cell area (the chute's development is an isometry)
  double m = 0, zmin = INFINITY, zmax = -INFINITY;
  vtkDataArray* h = g->GetCellData()->GetArray("h");
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) {
    double p[3][3];
    for (int i = 0; i < 3; ++i) g->GetPoint(g->GetCell(c)->GetPointId(i), p[i]);
    m += h->GetTuple1(c) * vtkTriangle::TriangleArea(p[0], p[1], p[2]);
  }
  for (vtkIdType i = 0; i < g->GetNumberOfPoints(); ++i) {
    double p[3];
    g->GetPoint(i, p);
    zmin = std::min(zmin, p[2]), zmax = std::max(zmax, p[2]);
  }
  EXPECT_NEAR(m, sum.mass_initial, 1e-3 * sum.mass_initial);
  const double deg = M_PI / 180, k = 40 * deg / 0.1465;
  EXPECT_NEAR(zmax - zmin, 0.9335 * std::sin(40 * deg) + (1 - std::cos(40 * deg)) / k, 1e-9);
  // on the incline the velocity lies in the bed plane: v_z / v_x = -tan 40 degrees
  vtkDataArray* v = g->GetCellData()->GetArray("velocity");
  int checked = 0;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) {
    double p[3];
    g->GetPoint(g->GetCell(c)->GetPointId(0), p);
    const double* vel = v->GetTuple3(c);
    if (p[0] < 0.9335 * std::cos(40 * deg) - 0.05 && vel[0] > 0.1) {
      EXPECT_NEAR(vel[2] / vel[0], -std::tan(40 * deg), 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}
