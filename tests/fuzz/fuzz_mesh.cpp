// libFuzzer target: the mesh reader granfv owns. Bytes as the mesh worker's RawMesh file
// (parse_raw_mesh), then, whatever it returns, through check_mesh and build_mesh; and bytes as a
// small triangulation with indices in range. Each must either accept its input or throw
// InputError. (gmsh's own .msh parser is not granfv's code and is not instrumented here.)
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "common/error.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_process.hpp"
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  try {
    std::string file = "GRANFVR1";
    file.append(reinterpret_cast<const char*>(data), size);
    const granfv::RawMesh parsed = granfv::parse_raw_mesh(file, "fuzz.raw");
    if (granfv::check_mesh(parsed).ok()) granfv::build_mesh(parsed);
  } catch (const granfv::InputError&) {
  }
  const int nodes = 3 + data[0] % 29, tris = data[1] % 41;
  std::size_t pos = 2;
  auto byte = [&]() -> std::uint8_t { return pos < size ? data[pos++] : 0; };
  granfv::RawMesh raw;
  raw.source = "fuzz.msh";
  raw.boundary_names = {"wall", "outflow"};
  for (int i = 0; i < nodes; ++i) raw.nodes.push_back({byte() / 16.0, byte() / 16.0, byte() / 64.0});
  for (int t = 0; t < tris; ++t) raw.triangles.push_back({byte() % nodes, byte() % nodes, byte() % nodes});
  while (pos + 2 < size) raw.boundary_edges.push_back({byte() % nodes, byte() % nodes, byte() % 2});
  try {
    if (granfv::check_mesh(raw).ok()) granfv::build_mesh(raw);
  } catch (const granfv::InputError&) {
  }
  return 0;
}
