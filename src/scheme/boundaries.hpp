// Boundary kinds as one table (docs/extending.md): each kind is a struct here — its scene name,
// the keys its scene table takes, its ghost state and whether it brings material in — and an
// entry of the list BoundaryKindList. The scene parser, the solver and the active set read the
// table; the solver's ghost is the kind's own inline function (the same bits as code written in
// place). The ghost works on primitive states (h, u, v, model extras): no physics here.
#pragma once
#include <array>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace granfv {

// The kinds, in the order of BoundaryKindList.
enum class BoundaryKind { wall, outflow, inflow, discharge, fixed_depth };

struct BoundaryCondition {
  BoundaryKind kind = BoundaryKind::wall;
  // inflow: the primitive state (h, u, v, model extras); discharge: the extras (a transported
  // fraction) of what comes in, with h = 1 and u = v = 0
  std::array<double, 8> inflow{};
  double discharge = 0.0;  // discharge: q [m²/s], inwards
  double depth = 0.0;      // fixed_depth: h [m]
};

// What a ghost state may use besides the inside state P and the outward unit normal (nx, ny).
struct GhostContext {
  double time;       // the stage's time [s]
  double dry_depth;  // below it a cell takes no inflow (numerics.dry_depth)
};

// Each kind: name, description, keys (of its scene table besides kind), ghost<NP>(bc, P, nx, ny,
// at, G), brings_material(bc) (the cells beside it can gain material: they seed the active set),
// prescribes_fraction (material coming in carries the prescribed transported fraction).
struct WallBoundary {
  static constexpr BoundaryKind kind = BoundaryKind::wall;
  static constexpr const char* name = "wall";
  static constexpr const char* description = "reflecting: the normal velocity mirrored";
  static std::vector<const char*> keys() { return {}; }
  template <int NP>
  static void ghost(const BoundaryCondition&, const double* P, double nx, double ny, const GhostContext&, double* G) {
    for (int v = 0; v < NP; ++v) G[v] = P[v];
    const double un = P[1] * nx + P[2] * ny;
    G[1] = P[1] - 2 * un * nx;
    G[2] = P[2] - 2 * un * ny;
  }
  static bool brings_material(const BoundaryCondition&) { return false; }
  static constexpr bool prescribes_fraction = false;
};

struct OutflowBoundary {
  static constexpr BoundaryKind kind = BoundaryKind::outflow;
  static constexpr const char* name = "outflow";
  static constexpr const char* description = "transmissive: the inside state copied";
  static std::vector<const char*> keys() { return {}; }
  template <int NP>
  static void ghost(const BoundaryCondition&, const double* P, double, double, const GhostContext&, double* G) {
    for (int v = 0; v < NP; ++v) G[v] = P[v];
  }
  static bool brings_material(const BoundaryCondition&) { return false; }
  static constexpr bool prescribes_fraction = false;
};

struct InflowBoundary {
  static constexpr BoundaryKind kind = BoundaryKind::inflow;
  static constexpr const char* name = "inflow";
  static constexpr const char* description = "a prescribed state";
  static std::vector<const char*> keys() { return {"depth", "velocity", "solid_fraction"}; }
  template <int NP>
  static void ghost(const BoundaryCondition& bc, const double*, double, double, const GhostContext&, double* G) {
    for (int v = 0; v < NP; ++v) G[v] = bc.inflow[v];
  }
  static bool brings_material(const BoundaryCondition& bc) { return bc.inflow[0] > 0.0; }
  static constexpr bool prescribes_fraction = true;
};

// the inward normal velocity q / h with the inside depth (no inflow into a dry cell)
struct DischargeBoundary {
  static constexpr BoundaryKind kind = BoundaryKind::discharge;
  static constexpr const char* name = "discharge";
  static constexpr const char* description = "a prescribed inward discharge per width, the inside depth";
  static std::vector<const char*> keys() { return {"discharge", "solid_fraction"}; }
  template <int NP>
  static void ghost(const BoundaryCondition& bc, const double* P, double nx, double ny, const GhostContext& at, double* G) {
    for (int v = 0; v < NP; ++v) G[v] = P[v];
    const double un = P[0] > at.dry_depth ? -bc.discharge / P[0] : 0.0;
    G[1] = un * nx;
    G[2] = un * ny;
    for (int v = 3; v < NP; ++v) G[v] = bc.inflow[v];
  }
  static bool brings_material(const BoundaryCondition&) { return false; }
  static constexpr bool prescribes_fraction = true;
};

// the depth prescribed, the inside discharge kept
struct FixedDepthBoundary {
  static constexpr BoundaryKind kind = BoundaryKind::fixed_depth;
  static constexpr const char* name = "fixed_depth";
  static constexpr const char* description = "a prescribed depth, the inside discharge";
  static std::vector<const char*> keys() { return {"depth"}; }
  template <int NP>
  static void ghost(const BoundaryCondition& bc, const double* P, double, double, const GhostContext&, double* G) {
    for (int v = 0; v < NP; ++v) G[v] = P[v];
    if (bc.depth > 0.0) {
      G[1] = P[1] * P[0] / bc.depth;
      G[2] = P[2] * P[0] / bc.depth;
    }
    G[0] = bc.depth;
  }
  static bool brings_material(const BoundaryCondition& bc) { return bc.depth > 0.0; }
  static constexpr bool prescribes_fraction = false;
};

// The table: one entry per kind, in the enum's order.
using BoundaryKindList = std::tuple<WallBoundary, OutflowBoundary, InflowBoundary, DischargeBoundary, FixedDepthBoundary>;

// Calls f(Kind{}) with the kind's struct.
template <class F>
void with_boundary_kind(BoundaryKind kind, F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (void)((static_cast<std::size_t>(kind) == I ? (f(std::tuple_element_t<I, BoundaryKindList>{}), true) : false) || ...);
  }(std::make_index_sequence<std::tuple_size_v<BoundaryKindList>>{});
}

// The table for the scene parser and messages.
struct BoundaryKindInfo {
  BoundaryKind kind;
  std::string name, description;
  std::vector<const char*> keys;
  bool prescribes_fraction;
};
const std::vector<BoundaryKindInfo>& boundary_kinds();
// nullptr when name is no kind's
const BoundaryKindInfo* find_boundary_kind(const std::string& name);
// "wall, outflow, ..." for messages
std::string boundary_kind_names();
bool brings_material(const BoundaryCondition& bc);

}  // namespace granfv
