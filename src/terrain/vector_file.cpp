#include "terrain/vector_file.hpp"

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <limits>
#include <cstdlib>
#include <memory>

#include "common/error.hpp"
#include "common/files.hpp"
#include "terrain/gdal_session.hpp"

namespace granfv {

namespace {

const char* kind_name(ShapeKind k) {
  switch (k) {
    case ShapeKind::point: return "points";
    case ShapeKind::line: return "lines";
    case ShapeKind::polygon: return "polygons";
  }
  return "?";
}

std::vector<MapPoint> points_of(const OGRSimpleCurve& curve) {
  std::vector<MapPoint> out(static_cast<std::size_t>(curve.getNumPoints()));
  const bool three_d = curve.Is3D();
  for (int i = 0; i < curve.getNumPoints(); ++i)
    out[static_cast<std::size_t>(i)] = {curve.getX(i), curve.getY(i),
                                        three_d ? curve.getZ(i) : std::numeric_limits<double>::quiet_NaN()};
  return out;
}

// A polygon's ring, closed, with at least three distinct points and finite coordinates.
std::vector<MapPoint> closed_ring(const OGRLinearRing& ring, const std::string& path, int feature) {
  std::vector<MapPoint> pts = points_of(ring);
  const auto where = "feature " + std::to_string(feature);
  for (const auto& p : pts)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw InputError(path, where, "has a vertex that is not a finite number");
  if (pts.empty()) throw InputError(path, where, "has an empty ring");
  if (pts.front().x != pts.back().x || pts.front().y != pts.back().y) pts.push_back(pts.front());
  if (pts.size() < 4) throw InputError(path, where, "has a ring of fewer than three distinct points: not an area");
  return pts;
}

void add_geometry(const OGRGeometry& g, ShapeKind kind, Shape base, const std::string& path, std::vector<Shape>& out) {
  const auto type = wkbFlatten(g.getGeometryType());
  const auto where = "feature " + std::to_string(base.feature);
  if (type == wkbMultiPolygon || type == wkbMultiLineString || type == wkbMultiPoint || type == wkbGeometryCollection) {
    for (const OGRGeometry* part : *g.toGeometryCollection()) add_geometry(*part, kind, base, path, out);
    return;
  }
  Shape s = std::move(base);
  s.kind = kind;
  if (kind == ShapeKind::polygon && type == wkbPolygon) {
    const OGRPolygon& poly = *g.toPolygon();
    if (!poly.getExteriorRing()) throw InputError(path, where, "is a polygon without a ring");
    s.parts.push_back(closed_ring(*poly.getExteriorRing(), path, s.feature));
    for (int i = 0; i < poly.getNumInteriorRings(); ++i)
      s.parts.push_back(closed_ring(*poly.getInteriorRing(i), path, s.feature));
  } else if (kind == ShapeKind::polygon && type == wkbLineString) {
    // a release drawn as a line: an area only when the line closes on itself
    const auto pts = points_of(*g.toLineString());
    if (pts.size() < 4 || pts.front().x != pts.back().x || pts.front().y != pts.back().y)
      throw InputError(path, where, "is a line that does not close on itself, expected a closed area (polygon)");
    s.parts.push_back(pts);
  } else if (kind == ShapeKind::line && type == wkbLineString) {
    s.parts.push_back(points_of(*g.toLineString()));
    if (s.parts.back().size() < 2) throw InputError(path, where, "is a line of fewer than two points");
  } else if (kind == ShapeKind::point && type == wkbPoint) {
    s.parts.push_back({{g.toPoint()->getX(), g.toPoint()->getY()}});
  } else {
    throw InputError(path, where,
                     std::string("is a ") + OGRGeometryTypeToName(g.getGeometryType()) + ", expected " + kind_name(kind));
  }
  for (const auto& part : s.parts)
    for (const auto& p : part)
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw InputError(path, where, "has a vertex that is not a finite number");
  out.push_back(std::move(s));
}

}  // namespace

std::optional<double> ShapeFile::number(std::size_t i, const std::string& field) const {
  bool known = false;
  for (const auto& f : fields) known = known || f == field;
  if (!known) return std::nullopt;
  const auto where = "feature " + std::to_string(shapes[i].feature);
  const auto it = shapes[i].attributes.find(field);
  if (it == shapes[i].attributes.end()) throw InputError(path, where, "attribute '" + field + "' is empty, expected a number");
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v))
    throw InputError(path, where, "attribute '" + field + "' is '" + it->second + "', expected a number");
  return v;
}

ShapeFile read_shapes(const std::string& path, ShapeKind kind, const std::string& what) {
  require_regular_file(path, std::uintmax_t{1} << 32, what);
  GdalSession gdal;
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!ds) throw InputError(path, "", "is not a vector file GDAL reads (expected " + what + "): " + gdal.last_error());
  if (ds->GetLayerCount() < 1) throw InputError(path, "", "has no layer (expected " + what + ")");
  OGRLayer* layer = ds->GetLayer(0);
  ShapeFile file;
  file.path = path;
  file.crs_wkt = crs_wkt_of(layer->GetSpatialRef());
  OGRFeatureDefn* defn = layer->GetLayerDefn();
  for (int i = 0; i < defn->GetFieldCount(); ++i) file.fields.push_back(defn->GetFieldDefn(i)->GetNameRef());
  layer->ResetReading();
  int number = 0;
  while (std::unique_ptr<OGRFeature> f{layer->GetNextFeature()}) {
    Shape base;
    base.feature = number++;
    for (int i = 0; i < f->GetFieldCount(); ++i)
      if (f->IsFieldSetAndNotNull(i)) base.attributes[file.fields[static_cast<std::size_t>(i)]] = f->GetFieldAsString(i);
    const OGRGeometry* g = f->GetGeometryRef();
    if (!g || g->IsEmpty()) throw InputError(path, "feature " + std::to_string(base.feature), "has no geometry");
    add_geometry(*g, kind, std::move(base), path, file.shapes);
  }
  if (file.shapes.empty()) throw InputError(path, "", std::string("holds no ") + kind_name(kind) + " (expected " + what + ")");
  return file;
}

double ring_area(const std::vector<MapPoint>& ring) {
  double twice = 0.0;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) twice += ring[i].x * ring[i + 1].y - ring[i + 1].x * ring[i].y;
  return 0.5 * twice;
}

bool inside_polygon(const Shape& polygon, double x, double y) {
  bool inside = false;
  for (const auto& ring : polygon.parts)
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      const MapPoint& a = ring[i];
      const MapPoint& b = ring[j];
      if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) inside = !inside;
    }
  return inside;
}

}  // namespace granfv
