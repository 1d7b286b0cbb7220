// Checkpoint and restart: a restarted run is bitwise identical to an uninterrupted one; foreign
// and corrupt checkpoints are refused; an interrupted run leaves a checkpoint that continues.
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <filesystem>
#include <fstream>

#include "app/simulation.hpp"
#include "common/error.hpp"
#include "io/checkpoint.hpp"
#include "io/scene.hpp"
#include "../unit/test_support.hpp"

using namespace granfv;

namespace {
Scene short_scene(double end, int time_levels = 1, double output_interval = 0.1) {
  Scene sc = read_scene(test::source_path("tests/data/cap_on_plain_chute.toml"));
  sc.end_time = end;
  sc.output_interval = output_interval;
  sc.numerics.time_levels = time_levels;
  return sc;
}
std::vector<double> field(const std::string& vtu, const char* name) {
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(vtu.c_str());
  r->Update();
  vtkDataArray* a = r->GetOutput()->GetCellData()->GetArray(name);
  std::vector<double> v;
  for (vtkIdType i = 0; a && i < a->GetNumberOfTuples() * a->GetNumberOfComponents(); ++i)
    v.push_back(a->GetComponent(i / a->GetNumberOfComponents(), static_cast<int>(i % a->GetNumberOfComponents())));
  return v;
}
}  // namespace

TEST(Restart, ContinuesBitwiseIdenticallyFromACheckpoint) {
  for (const int levels : {1, 3}) {  // global and local time steps
    RunOptions whole;
    whole.output_directory = test::fresh_dir("restart_whole" + std::to_string(levels));
    whole.quiet = true;
    const RunSummary a = run_scene(short_scene(0.4, levels), whole);

    RunOptions first;
    first.output_directory = test::fresh_dir("restart_split" + std::to_string(levels));
    first.quiet = true;
    const RunSummary b1 = run_scene(short_scene(0.2, levels), first);
    ASSERT_TRUE(std::filesystem::exists(b1.checkpoint));
    RunOptions second = first;
    second.restart = b1.checkpoint;
    const RunSummary b2 = run_scene(short_scene(0.4, levels), second);

    EXPECT_EQ(a.steps, b2.steps);
    EXPECT_EQ(a.outputs_written, b2.outputs_written);
    for (const char* name : {"h", "velocity", "h_max", "speed_max"}) {
      const auto x = field(whole.output_directory + "/cap_on_plain_chute_0004.vtu", name);
      const auto y = field(first.output_directory + "/cap_on_plain_chute_0004.vtu", name);
      ASSERT_FALSE(x.empty());
      ASSERT_EQ(x, y) << name << ", " << levels << " time levels";  // bitwise
    }
    std::ifstream pvd(b2.pvd);
    const std::string text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
    for (int k = 0; k <= 4; ++k) EXPECT_NE(text.find("cap_on_plain_chute_000" + std::to_string(k) + ".vtu"), std::string::npos);
  }
}

TEST(Restart, ARunEndedOnTheOutputGridContinuesBitwiseWhenItsEndIsRaised) {
  // 3 * 0.05 is 0.15000000000000002 in doubles: the grid's times are rounded to the decimals a
  // user types, so a run ended at 0.15 stops where the run to 0.3 passes
  RunOptions whole;
  whole.output_directory = test::fresh_dir("restart_grid_whole");
  whole.quiet = true;
  run_scene(short_scene(0.3, 1, 0.05), whole);
  RunOptions first;
  first.output_directory = test::fresh_dir("restart_grid_split");
  first.quiet = true;
  const RunSummary b1 = run_scene(short_scene(0.15, 1, 0.05), first);
  RunOptions second = first;
  second.restart = b1.checkpoint;
  run_scene(short_scene(0.3, 1, 0.05), second);
  for (const char* name : {"h", "velocity"}) {
    const auto x = field(whole.output_directory + "/cap_on_plain_chute_0006.vtu", name);
    const auto y = field(first.output_directory + "/cap_on_plain_chute_0006.vtu", name);
    ASSERT_FALSE(x.empty());
    EXPECT_EQ(x, y) << name;
  }
}

TEST(Restart, RefusesForeignAndCorruptCheckpoints) {
  RunOptions first;
  first.output_directory = test::fresh_dir("restart_refuse");
  first.quiet = true;
  const RunSummary b1 = run_scene(short_scene(0.1), first);
  // another scene: a different friction angle
  Scene other = short_scene(0.2);
  other.parameters_of<DryModel>().basal_friction_angle *= 1.01;
  RunOptions again = first;
  again.restart = b1.checkpoint;
  try {
    run_scene(other, again);
    FAIL() << "a checkpoint of another scene was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("belongs to another scene"), std::string::npos) << e.what();
  }
  // one flipped byte in the middle
  const std::string corrupt = first.output_directory + "/corrupt.ckpt";
  std::filesystem::copy_file(b1.checkpoint, corrupt);
  {
    std::fstream f(corrupt, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(std::filesystem::file_size(corrupt) / 2));
    f.put('\x5a');
  }
  again.restart = corrupt;
  try {
    run_scene(short_scene(0.2), again);
    FAIL() << "a corrupt checkpoint was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("corrupt.ckpt"), std::string::npos) << e.what();
  }
  // truncated
  std::filesystem::resize_file(corrupt, 20);
  EXPECT_THROW(CheckpointReader{corrupt}, InputError);
}

TEST(Restart, AnInterruptedRunLeavesACheckpointThatFinishesTheRun) {
  RunOptions whole;
  whole.output_directory = test::fresh_dir("restart_ref");
  whole.quiet = true;
  const RunSummary a = run_scene(short_scene(0.3), whole);

  RunOptions cut;
  cut.output_directory = test::fresh_dir("restart_cut");
  cut.quiet = true;
  cut.stop_after_steps = 37;  // as if SIGINT arrived there
  const RunSummary b1 = run_scene(short_scene(0.3), cut);
  EXPECT_TRUE(b1.interrupted);
  EXPECT_TRUE(std::filesystem::exists(cut.output_directory + "/cap_on_plain_chute_interrupted.vtu"));
  RunOptions resume = cut;
  resume.stop_after_steps = -1;
  resume.restart = b1.checkpoint;
  const RunSummary b2 = run_scene(short_scene(0.3), resume);
  EXPECT_FALSE(b2.interrupted);
  EXPECT_EQ(b2.steps, a.steps);
  EXPECT_EQ(field(whole.output_directory + "/cap_on_plain_chute_0003.vtu", "h"),
            field(cut.output_directory + "/cap_on_plain_chute_0003.vtu", "h"));
}
