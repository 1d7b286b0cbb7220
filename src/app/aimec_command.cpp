#include "app/aimec_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "common/error.hpp"
#include "common/files.hpp"

namespace granfv {

namespace {

// PREFIX_type.tif, else PREFIX_type.asc; "" when neither exists.
std::string result_file(const std::string& prefix, const std::string& type) {
  for (const char* ext : {".tif", ".asc"}) {
    const std::string f = prefix + "_" + type + ext;
    if (std::filesystem::exists(f)) return f;
  }
  return "";
}

struct Compared {
  std::string type, unit;
  FieldAlongPath reference, simulation;
};

std::string row(const std::string& name, double ref, double sim) {
  char line[200];
  const double rel = ref != 0.0 ? (sim - ref) / std::abs(ref) : NAN;
  std::snprintf(line, sizeof line, "%-34s %12.4g %12.4g %+9.1f %%\n", name.c_str(), ref, sim, 100.0 * rel);
  return line;
}

// The table on stdout, and the summary and sections CSVs when asked for.
void report(const AimecCommand& c, const PathGrid& grid, const std::vector<Compared>& fields, const Runout& rr,
            const Runout& rs, const AreaComparison& areas) {
  const double thr = c.options.threshold;
  std::ostringstream out, summary;
  char line[300];
  std::snprintf(line, sizeof line,
                "aimec: %s along %s: %d sections x %d columns, %.0f m wide; runout area from s = %.1f m (%.1f deg)\n",
                c.simulation.c_str(), c.path.c_str(), grid.sections, grid.columns, c.options.domain_width,
                grid.s[grid.start_of_runout_area], grid.start_of_runout_area_angle);
  out << line;
  std::snprintf(line, sizeof line, "%-34s %12s %12s %11s\n", "", "reference", "simulation", "difference");
  out << line;
  summary.precision(10);
  const auto add = [&](const std::string& key, const std::string& label, double ref, double sim) {
    out << row(label, ref, sim);
    summary << key << "," << ref << "," << sim << "\n";
  };
  char label[80];
  std::snprintf(label, sizeof label, "runout s [m] (ppr > %g kPa)", thr);
  add("runout_s", label, rr.found ? rr.s : NAN, rs.found ? rs.s : NAN);
  add("runout_angle", "runout angle [deg]", rr.found ? rr.angle : NAN, rs.found ? rs.angle : NAN);
  for (const auto& f : fields) {
    add(f.type + "_max", f.type + " max [" + f.unit + "]", f.reference.max, f.simulation.max);
    add(f.type + "_mean", f.type + " mean [" + f.unit + "]", f.reference.mean, f.simulation.mean);
  }
  const double a = areas.reference();
  std::snprintf(line, sizeof line,
                "runout area, ppr > %g kPa: reference %.0f m2; true positive %.3f, false positive %.3f, false negative %.3f "
                "of it\n",
                thr, a, areas.true_positive / a, areas.false_positive / a, areas.false_negative / a);
  out << line;
  summary << "runout_x," << rr.x << "," << rs.x << "\nrunout_y," << rr.y << "," << rs.y << "\n";
  summary << "affected_area," << a << ",\ntrue_positive,," << areas.true_positive / a << "\nfalse_positive,," << areas.false_positive / a
          << "\nfalse_negative,," << areas.false_negative / a << "\n";
  if (!c.summary_csv.empty()) write_file_atomically(c.summary_csv, "key,reference,simulation\n" + summary.str());
  if (!c.sections_csv.empty()) {
    std::ostringstream csv;
    csv << "s,x,y,z";
    for (const auto& f : fields) csv << ",ref_" << f.type << "_max,sim_" << f.type << "_max,ref_" << f.type << "_mean,sim_" << f.type << "_mean";
    csv << "\n";
    const int centre = grid.columns / 2;
    for (int i = 0; i < grid.sections; ++i) {
      csv << grid.s[i] << "," << grid.x[grid.at(i, centre)] << "," << grid.y[grid.at(i, centre)] << "," << grid.z[i];
      for (const auto& f : fields)
        csv << "," << f.reference.cross_max[i] << "," << f.simulation.cross_max[i] << "," << f.reference.cross_mean[i] << ","
            << f.simulation.cross_mean[i];
      csv << "\n";
    }
    write_file_atomically(c.sections_csv, csv.str());
  }
  std::fputs(out.str().c_str(), stdout);
}

}  // namespace

int command_aimec(const AimecCommand& c) {
  const Raster dem = read_raster(c.dem, "the DEM (--dem)");
  const ShapeFile path = read_shapes(c.path, ShapeKind::line, "the avalanche path (--path)");
  if (!same_crs(dem.grid.crs_wkt, path.crs_wkt))
    throw InputError(c.path, "", "its CRS is not the DEM's (" + c.dem + "): reproject one of them");
  std::optional<MapPoint> split;
  if (!c.split.empty()) {
    const ShapeFile points = read_shapes(c.split, ShapeKind::point, "the split point (--split)");
    split = points.shapes.front().parts.front().front();
  }
  const std::string ref_ppr = result_file(c.reference, "ppr"), sim_ppr = result_file(c.simulation, "ppr");
  if (ref_ppr.empty()) throw InputError(c.reference + "_ppr.tif", "", "not found (nor .asc): the reference's peak pressure");
  if (sim_ppr.empty()) throw InputError(c.simulation + "_ppr.tif", "", "not found (nor .asc): the simulation's peak pressure");

  std::vector<Compared> fields;
  std::vector<std::vector<double>> ref_values, sim_values;
  PathGrid grid;
  for (const auto& [type, unit] : {std::pair{"ppr", "kPa"}, {"pft", "m"}, {"pfv", "m/s"}}) {
    const std::string rf = result_file(c.reference, type), sf = result_file(c.simulation, type);
    if (rf.empty() || sf.empty()) continue;
    const Raster ref = read_raster(rf, std::string("the reference's ") + type);
    const Raster sim = read_raster(sf, std::string("the simulation's ") + type);
    if (fields.empty()) {
      const double cell = c.options.cell_size > 0 ? c.options.cell_size : ref.grid.cell_x;
      grid = make_path_grid(dem, path.shapes.front().parts.front(), split, c.options, cell, c.path);
    }
    ref_values.push_back(along_path(ref, grid));
    sim_values.push_back(along_path(sim, grid));
    fields.push_back({type, unit, analyse_field(ref_values.back(), grid), analyse_field(sim_values.back(), grid)});
  }
  const double thr = c.options.threshold;
  report(c, grid, fields, find_runout(ref_values[0], fields[0].reference, grid, thr),
         find_runout(sim_values[0], fields[0].simulation, grid, thr), compare_areas(ref_values[0], sim_values[0], grid, thr));
  return 0;
}

}  // namespace granfv
