// The semi-discrete central-upwind finite-volume solver on triangles, one class for every model
// (one solver, templated on the model). A step is a fixed sequence of named,
// timed phases: primitives, reconstruct, flux, update (sources, friction, SSP combination).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "chute/profile.hpp"
#include "common/aligned.hpp"
#include "common/batch.hpp"
#include "mesh/mesh.hpp"
#include "models/model.hpp"
#include "scheme/limiter.hpp"
#include "scheme/options.hpp"
#include "solver/active_set.hpp"
#include "scheme/boundaries.hpp"
#include "solver/decomposition.hpp"
#include "solver/geometry.hpp"
#include "solver/rank_exchange.hpp"
#include "solver/ssp.hpp"

namespace granfv {

struct PhaseTimes {
  static constexpr int n = 4;
  static constexpr const char* names[n] = {"primitives", "reconstruct", "flux", "update"};
  std::array<double, n> seconds{};
  double total() const;
};

template <FlowModel Model>
class Solver {
 public:
  static constexpr int NC = Model::n_cons;
  static constexpr int NP = Model::n_prim;

  // conditions: one per mesh boundary name (mesh.boundary_names order).
  Solver(const Mesh& mesh, const ChuteProfile& chute, const Model& model, const SchemeOptions& options,
         std::vector<BoundaryCondition> conditions);

  const Mesh& mesh() const { return mesh_; }
  const Model& model() const { return model_; }
  const SchemeOptions& options() const { return options_; }
  const SlopeGeometry& slope(int c) const { return geo_.slope[c]; }
  int n_cells() const { return mesh_.n_cells; }

  // Conserved state, structure of arrays: cons(v)[cell].
  const double* cons(int v) const { return U_.data() + static_cast<std::size_t>(v) * mesh_.n_cells; }
  // The same, to write: the next step recomputes every cell's primitives from it.
  double* mutable_cons(int v) {
    primitives_current_ = false;
    return U_.data() + static_cast<std::size_t>(v) * mesh_.n_cells;
  }
  void set_primitive(int c, const double* P);
  // Primitive state of a cell with desingularised velocities (after a step: the one the solver
  // computed for the next stage).
  void primitive(int c, double* P) const {
    if (!primitives_current_) return stale_primitive(c, P);
    const double* source = &cell_[static_cast<std::size_t>(c) * NS];  // the last update's
    for (int v = 0; v < NP; ++v) P[v] = source[v];
  }
  double depth(int c) const;

  // One time step of at most dt_max; returns the step taken. Throws RunFailure (with the state
  // restored to the start of the step) on NaN, negative depth or a non-positive step.
  double step(double dt_max);
  // Undoes the last step (state, time, counters): for failures found after it.
  void restore_previous();
  // The semi-discrete operator at the current state, one stage's explicit right-hand side:
  // R = S(U) + bed source - (1/|T|) sum over edges of length times flux, per cell, R[v * n + c].
  // No draining, implicit step or thin-film safeguard; the state and time stay. For the
  // consistency check (verification/consistency.cpp).
  void semi_discrete_rhs(std::vector<double>& R);

  double time = 0.0;
  long steps = 0;
  double boundary_outflow = 0.0;  // total of the first conserved quantity that left through the boundary
  double last_dt = 0.0, last_outflow = 0.0;
  // the integral of the implicit source of the transported fraction (the mixture's dilatancy
  // source s_s over the area and time): m_s changes by this and by boundary fluxes only (a
  // serial run's; a distributed rank's adds the cells it computes, ghosts too)
  double fraction_source = 0.0, last_source = 0.0;
  long active_cell_steps = 0;  // cells computed, summed over steps (the step's active set; with
                               // local time steps, the cells each substep updates)
  long local_retakes = 0;      // local time steps taken again as one global step (a due edge's
                               // bound fell below its step during the macro step)
  int active_cells() const { return static_cast<int>(active_.cells().size()); }
  // The cells of the last step's active set.
  const std::vector<int>& active_cell_list() const { return active_.cells(); }
  // Every cell with material lies in these blocks of block_cells consecutive cells (ascending).
  static constexpr int block_cells = ActiveSet::block_cells;
  const std::vector<int>& material_blocks() const { return active_.candidates(); }
  long cell_steps = 0;
  PhaseTimes times;

  // The budget of chosen cells over the last step (solver/budget.cpp; the obstacles' loads,
  // docs/engineering.md), in conserved quantity times area: a cell's change over the step is
  // the sum of its parts, to round-off. Budgeted cells cost a serial pass over them per stage.
  struct CellBudget {
    double edge_in[3][NC];  // came in through local edge i (the applied flux, draining included)
    double bed[2];          // the well-balanced bed source, -weight grad b (momentum x, y)
    double source[NC];      // the model's explicit source (gravity along the slope)
    double rest[NC];        // everything after the explicit update: the model's implicit step
                            // (friction, drag, dilatancy), the thin-film safeguards, round-off clamps
  };
  void set_budget_cells(std::vector<int> cells);
  const std::vector<int>& budget_cells() const { return budget_cells_; }
  const std::vector<CellBudget>& budget() const { return budget_; }

  // A gate (docs/scheme.md, "Gates"): interior edges that are walls at t = 0 and open
  // linearly over opening_time [s] (0: open from the start). At the open share f each side
  // sees f times the edge's flux and 1 - f times a wall's (the gate's load goes into the
  // budget's bed part).
  void set_gate(std::vector<int> edges, double opening_time);

  // A distributed run (docs/distributed.md): this rank computes its region of the mesh (its
  // owned cells and their ghosts), receives the ghosts' states from their owners at every stage,
  // and takes the step, the choice to unfreeze and any failure over all ranks, so that its owned
  // cells get the serial run's bits. The solver's mesh is the region's, the decomposition in its
  // numbers (local_region); once per solver (a repartition builds a new one on the new region).
  // Both must outlive the solver.
  void set_decomposition(const Decomposition& decomposition, RankExchange& exchange);
  const Decomposition* decomposition() const { return decomposition_; }

 private:
  template <class T>
  T velocity_factor(T h, T M) const;  // desingularised 1/M
  void stale_primitive(int c, double* P) const;      // primitive() from U_
  int stages() const;  // of the time integrator
  // the step's parts: a stage's primitives (and at the first, the step's start and the active
  // set); its reconstruction and fluxes (returns the step the edges allow); the first stage's
  // choice of the Euler step (the stage again without freezing if a frozen film might need a
  // shorter one)
  void start_stage(int stage, bool from_outside);
  double stage_fluxes();
  void apply_gate();  // the gate's edges: their flux scaled, the closed part's wall load added
  // (length: the step in Euler steps of dt_cfl's size)
  double first_step(double dt_cfl, double dt_max, double length, bool& to_dt_max);
  double global_step(double dt_max);
  // Local time steps (numerics.time_levels > 1; solver/local_steps.cpp, docs/scheme.md): one
  // macro step of 2^(levels - 1) finest steps; a macro step whose due edge outgrows its step, or
  // where a cell owes more than it holds, is taken again as a global step.
  double local_step(double dt_max);
  void assign_levels(double finest);  // cell and edge levels, and the substeps' lists
  // the substep stage's draining factors of the due cells (false: a cell holds less than it
  // owes now), then each due edge's flux to apply until it is computed again
  bool drain_local(int substep, int stage, const int* cells, int count, int due_level);
  void apply_local(int stage, const int* edges, int count);
  // a substep stage's update of the due cells (fail()s where a state went bad)
  void update_local(int stage, const int* cells, int count, int due_level);
  // what cell c applies of its local edge i's stored flux per unit of its own step
  double applied_share(int c, int i, int stage, int due_level) const;
  void budget_local(int stage, int due_level);
  // a stage's state before its implicit part: the thin films' momentum; returns the depth
  double settle_thin(double* Uc) const;
  // from_outside: the state was set from outside since the last build (every cell may hold
  // material); freeze: leave out films at rest far from moving or thick material (docs/scheme.md)
  void build_active_set(const double* U, bool from_outside, bool freeze);
  // the cells beside a boundary that brings material in (an inflow with depth, a fixed depth > 0)
  static std::vector<int> source_cells(const Mesh& mesh, const std::vector<BoundaryCondition>& conditions);
  // one lane per cell of the batches the model's implicit step takes (common/batch.hpp)
  using CellLanes = LanesOf<Model::implicit_step_lanes>;
  // The primitives of conserved states U (T: double or CellLanes), with desingularised velocities,
  // and the transported fraction Y. Every caller computes in CellLanes, so a cell gets the
  // same bits from each (lanes do not mix).
  template <class T>
  void lane_primitives(const T* U, T* P, T& Y) const;
  // A cell's record: the primitives, the surface level used for the gradients (the flat rest
  // level where the cell is partially flooded), [Y].
  void store_primitives(int c, const double* P, double Y, double* out) const;
  // The record of cell c from its conserved state Uc (out of line: every caller gets the same bits).
  void cell_primitives(int c, const double* Uc, double* out) const;
  void compute_primitives(const double* U);  // every cell, into both buffers
  void reconstruct(const int* cells, int count);
  template <int NGP, bool SECOND, Limiter LIMITER>
  void reconstruct_cells(const int* cells, int count);
  double compute_fluxes(const int* edges, int count);  // returns the step the edges allow
  // the viscosity's edge geometry and step bounds, at construction (a model with a viscosity)
  [[gnu::noinline]] void set_up_viscosity();
  // the velocity gradients of the active cells (velocity_gradient_), for the viscous fluxes
  void compute_velocity_gradients();
  // compute_fluxes' viscous part of a batch of edges, into its fluxes H; the step it allows
  double add_viscous_fluxes(const int* edges, int count, const Batch& radius, Batch* H) const;
  template <int NGP>
  double compute_fluxes_at(const int* edges, int count);
  void compute_drain_factors(const double* U, double dt);
  // where a cell's edge fractions would send out more of a species than it holds, pulls its
  // outgoing edges' fraction fluxes toward its cell fraction (in flux_): for every active cell
  // without draining (with it, compute_drain_factors does it; limit_fraction, below)
  void compute_fraction_limits(const double* U, double dt);
  // The stage formula (solver_inline.hpp): Ue = base + dt (S(U) - acc / |T|) + dt (bed source),
  // S the model's explicit source at U, returned too.
  void euler_increment(int c, const double* U, const double* base, const double* acc, double dt, double* Ue,
                       double* S) const;
  // A stage's update of cell c before its implicit part, from the applied fluxes' sum acc:
  // Uc, and its input state Us (from Ustage); returns Uc's depth. The global and the local steps'.
  double stage_output(int c, const double* acc, const double* Ustage, const double* U0, double a0, double dt, double* Uc,
                      double* Us) const;
  // explicit_stage: stage_output of active cell k with the stage's fluxes.
  double explicit_stage(int k, const double* Ustage, const double* U0, double a0, double dt, double* Uc,
                        double* Us) const;
  // A stage's output of cell c into Uout; false where it is not finite or negative in depth.
  bool store_state(int c, const double* Uc, double* Uout) const;
  // whether a cell of this depth before its implicit part gets limit_thin_speed
  bool speed_limited(double h) const { return h >= options_.dry_depth && h < options_.speed_limit_depth; }
  // where an update stored a bad state: fail() at the lowest such cell (distributed: record it)
  void report_bad_state(const double* U);
  // returns the area integral of the implicit change of the transported fraction
  double update(const double* Ustage, const double* U0, double a0, double dt, double* Uout);
  void ghost(const double* P, int e, double* G) const;
  void limit_thin_speed(int c, double* Uc) const;  // numerics.speed_limit_depth
  [[noreturn]] void fail(int c, const std::string& what);
  std::string failure_message(int c, const std::string& what) const;  // fail()'s diagnosis

  const Mesh& mesh_;
  ChuteProfile chute_;
  Model model_;
  SchemeOptions options_;
  std::vector<BoundaryCondition> conditions_;
  std::vector<char> prescribes_fraction_;       // per condition: what comes in carries its own fraction
  double stage_time_ = 0.0;                     // the time of the stage under way (boundary data)
  ActiveSet active_;
  // the mesh as the scheme reads it (solver/geometry.hpp); set_decomposition leaves out the
  // edges of other ranks' cells from the step (their radii infinite)
  SchemeGeometry geo_;
  double eps4_;

  // a model with a viscous stress (models: viscosity()): its momentum diffusion through the
  // interior edges (solver/fluxes.cpp, add_viscous_fluxes)
  static constexpr bool has_viscosity = ViscousModel<Model>;
  double viscosity_ = 0.0;                    // the model's, 0: no viscous fluxes
  std::vector<std::array<double, 3>> edge_centroid_line_;  // per edge: (x_R - x_L) / |.|, 1 / |x_R - x_L|
  std::vector<double> edge_viscous_dt_;        // per edge: the step its viscous flux allows
  std::vector<std::array<double, 4>> velocity_gradient_;  // per cell: du/dx, du/dy, dv/dx, dv/dy
  std::vector<double> U_, U0_;                // conserved states
  // per cell, cell by cell: the primitives, the surface used for gradients, [Y]. Two
  // buffers: a stage reads cell_ (its start) while its update writes the next stage's into
  // next_; then they swap.
  // a transported mass fraction (the mixture's): its cell value Y = U[f] / U[0] travels with the
  // primitives, last, so the flux finds the donor's beside the reconstructed states
  static constexpr bool has_fraction = FractionModel<Model>;
  // primitives, surface, [Y], padded to 4 or 8 entries: a record never straddles two cache
  // lines, so a neighbour's gather reads one
  static constexpr int NS = NP + 1 + has_fraction <= 4 ? 4 : 8;
  static constexpr int NQ = NP + has_fraction;      // an edge point's record: primitives, [Y]
  AlignedVector<double> cell_, next_;
  bool primitives_current_ = false;          // cell_ holds the primitives of U_
  AlignedVector<double> pts_;                 // reconstructed primitives at edge points: ((e*2+side)*ngp+g)*NQ+v
  std::vector<double> bed_source_;            // per cell: x, y (well-balanced -weight grad b)
  AlignedVector<double> flux_;                // per edge: NC components (per unit length)
  std::vector<double> drain_;                 // per cell: outflow factor in [0, 1]
  long last_active_ = 0;  // the cells of the last step's active set
  long last_updates_ = 0;  // what the last step added to active_cell_steps
  // local time steps (empty without): per edge, the step its last flux allows and the flux its
  // cells apply at each of the two stages until it is computed again (per unit length, the
  // donor's draining factor in); the substep's start state; the levels; the active cells and
  // edges by level, with the ends of each level's prefix; the step of each level
  std::vector<double> edge_dt_, edge_applied_, Usub_;
  std::vector<unsigned char> cell_level_, edge_level_, level_scratch_;
  // per cell (and the outside, last): its outflow is paid at once; per edge and stage: its
  // stored flux's donor pays it at once
  std::vector<unsigned char> lump_, edge_lumped_;
  std::vector<unsigned char> mixed_;  // per cell: it has an edge of a coarser level than its own
  std::vector<int> local_cells_, local_edges_;
  std::array<int, 8> local_cell_end_{}, local_edge_end_{};
  std::array<double, 8> level_step_{};
  std::vector<double> film_dt_bound_;   // per cell: the shortest step the edges of a film at rest there allow
  double stage_outflow(double dt) const;      // first-quantity outflow of one Euler stage
  // What the update applies of edge i's flux per unit flux: its signed length, times the donor's
  // draining factor (numerics.draining)
  double applied_length(int c, const CellFaces& faces, int i, double mass_flux) const;
  // compute_fraction_limits for one cell, its draining factor and content given
  void limit_fraction(int c, const CellFaces& faces, double drain, double content, double dt);
  // the budget's parts of one stage: before its update (which overwrites the stage's state), the
  // explicit increments; after it, the rest
  void budget_explicit(int stage, double dt, const SspTableau& rk);
  void budget_rest(int stage, const SspTableau& rk);
  std::vector<int> gate_edges_;
  double gate_opening_ = 0.0;
  const Decomposition* decomposition_ = nullptr;
  RankExchange* exchange_ = nullptr;
  // receive_halo's: at a later stage, the active cells that read a received cell (after it
  // reconstructed the others)
  std::vector<int> late_cells_;
  std::vector<double> outflow_parts_;  // per boundary edge: the two factors of its part of the stage's outflow
  // the ghosts' states of this stage from their owners; at a later stage, while they travel,
  // the reconstruction of the active cells that read none of them
  void receive_halo(int stage);
  // the stage's reconstruction: the active cells, or those receive_halo left (late_cells_)
  [[gnu::noinline]] void reconstruct_stage();
  // stage_outflow's parts of this rank's owned edges (before the update), and after it one
  // reduction over the ranks: the parts, and any rank's failure (thrown); returns the stage's outflow
  void owned_outflow_parts(double dt);
  double finish_distributed_stage();
  int seedable_cells_ = 0;           // Decomposition::seedable's count
  bool all_seedable_live_ = false;   // the last active set was built with every such cell live
  bool early_reconstructed_ = false; // receive_halo reconstructed the stage's active cells but late_cells_
  // the lowest owned cell whose stored state is bad (negative: none) and its diagnosis
  long bad_cell_ = -1;
  std::string bad_message_;
  std::vector<int> budget_cells_;
  std::vector<CellBudget> budget_;
  std::vector<double> budget_expected_;  // per budgeted cell and component: the stage's explicit result
  // the flow's bending into cell c on a terrain, and the model's implicit step with its load
  // (solver/terrain.cpp)
  double inflow_bending(int c) const;
  template <class Visit>
  void for_each_inflow(int c, Visit&& visit) const;  // (solver/terrain.cpp)
  // the bed's reaction to the bending, with the kinks' turn of the inflow (solver/terrain.cpp)
  [[gnu::noinline]] void terrain_bed_reaction(int c, double* T) const;
  [[gnu::noinline]] void terrain_implicit_step(int c, double* Uc, const double* Us, double tau) const;
  // on a terrain, turns the pressure in the fluxes of the edges into the bed's plane (after
  // compute_fluxes_at)
  [[gnu::noinline]] void add_terrain_pressure(const int* edges, int count);
};

}  // namespace granfv
