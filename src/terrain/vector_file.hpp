// GIS vector files (shapefile, GeoJSON, GeoPackage, anything GDAL/OGR reads) for real terrain:
// release areas and structures as polygons, paths as lines, split points as points, each with
// its attributes and the file's CRS (docs/terrain.md).
#pragma once
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace granfv {

struct MapPoint {
  double x = 0.0, y = 0.0;
  double z = std::numeric_limits<double>::quiet_NaN();  // a 3-D file's elevation, NaN in 2-D
};

enum class ShapeKind { point, line, polygon };

struct Shape {
  ShapeKind kind = ShapeKind::point;
  // polygon: the outer ring then the holes, each closed (its last point is its first);
  // line: one part per line string; point: one part of one point
  std::vector<std::vector<MapPoint>> parts;
  std::map<std::string, std::string> attributes;  // field name -> value as text; absent when null
  int feature = 0;                                // the feature's number in its layer (from 0)
};

struct ShapeFile {
  std::string path;
  std::string crs_wkt;  // "" when the file names no CRS
  std::vector<Shape> shapes;
  std::vector<std::string> fields;  // the layer's attribute names

  // The attribute `field` of shape i as a number: the value, std::nullopt when the layer has no
  // such field; throws InputError naming the file, the feature and the field when the value is
  // null or not a number.
  std::optional<double> number(std::size_t i, const std::string& field) const;
};

// Reads every feature of the file's first layer whose geometry is of kind `kind` (multi-part
// geometries become one shape per part; a polygon's rings are closed on reading and must have at
// least three distinct points). Throws InputError naming path and `what` when the file cannot be
// opened, has no layer, holds a feature of another kind, or holds none of this kind.
ShapeFile read_shapes(const std::string& path, ShapeKind kind, const std::string& what);

// Area of a closed ring by the shoelace formula (positive when counter-clockwise).
double ring_area(const std::vector<MapPoint>& ring);
// Whether (x, y) lies inside the polygon (outer ring, minus holes), by the even-odd rule.
bool inside_polygon(const Shape& polygon, double x, double y);

}  // namespace granfv
