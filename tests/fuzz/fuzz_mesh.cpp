// libFuzzer target: bytes as a triangulation (node coordinates, triangles, boundary edges).
// check_mesh and build_mesh must either accept it or reject it with InputError; indices are
// kept in range (an out-of-range index is the reader's job, not validation's).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "common/error.hpp"
#include "mesh/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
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
