// Position-based dynamics for snow grains.
//
// Müller et al. 2007 (the seed's pseudo-code) with the granular constraints
// of Macklin et al. 2014, "Unified particle physics for real-time
// applications":
//   per substep: v += g dt, damp, predict p = x + v dt, find neighbours once
//   (the lists are reused by every iteration);
//   per iteration, Gauss–Seidel per colour (pbd_gauss_seidel.cpp, the
//   default): grains visited cell colour by cell colour, each taking its
//   share of every contact's correction at once and leaving the partner's
//   share for it (so every pair correction conserves momentum), then
//   projecting itself out of the host, then friction per contact (Macklin
//   §6) on the relative tangential displacement over the substep: cancelled
//   entirely while it stays inside the static cone μs λ, λ the normal
//   correction this contact has applied over the substep, and reduced by at
//   most μk λ once it slides; each contact's budget is kept across
//   iterations (an accumulated, clamped correction, as in sequential-impulse
//   solvers). Or (gauss_seidel = false, pbd_jacobi.cpp) Jacobi with
//   averaging and over-relaxation (Macklin §4.2): every grain averages its
//   contacts' corrections over their count, which also divides the friction
//   of a grain in the bulk by its count (a layer on a slope then flows where
//   its μs should hold it: docs/grains.md, "Layers on slopes");
//   v = (p - x) / dt; grains in contact moving slower than the sleep
//   threshold keep their old position and fall asleep (Macklin §5.4's
//   particle sleeping).
//
// Sleeping grains cost (almost) nothing: a substep works on the awake grains
// and the sleepers within one neighbour reach of them only (the "active"
// set, copied into compact arrays, whatever the fraction asleep). A sleeper
// wakes, with hysteresis, only when a grain near it moves by the sleep
// rule's own measure (its sleep clock is not running) or pushes it by more
// than the sleep ball plus g dt² (pbd_active_set.cpp, wake_sleepers); the
// woken grain moves with the others and falls asleep again if it stays in
// its ball. The other sleepers near awake or woken grains take part as fixed
// obstacles (zero inverse mass), and all the others are not touched: no
// prediction, host query, hashing or projection. What remains per sleeper is
// its entry in the sleepers' cell index. Sleeping is persistent: a grain that
// fell asleep stays where it is until woken, so gravity does not creep it
// down a slope substep by substep.
//
// Tunnelling guard and free flight: a grain's predicted step is capped at
// its radius, so it cannot pass through a thin host or another grain within
// a substep or leave its neighbour list; that caps its speed at r / dt
// (0.42 m/s for 0.88 mm grains at the generator's dt = 1/480 s). A grain
// in free flight takes its full step instead: awake, with no neighbour at
// its capped prediction, and nothing it could touch along the sweep x ->
// x + step this substep: the host field stays above touching distance along
// it (a march of distance queries, each clearing what a 2-Lipschitz field
// allows) and every other grain's motion (its prediction, or its full step
// if it may fly free too) keeps at least r_i + r_j + margin away from it
// (closest approach of the two linear motions, found through the neighbour
// hash). Free grains have no contacts by construction, so the neighbour
// lists and the colour schedule stay valid. What still caps speed: grains
// in contact or near anything (piles, clumps and streams falling together,
// grains about to land) move at most r per substep, i.e. r / dt; a dense
// flow of small grains needs more substeps to move faster (dt < r / v).
// What free flight gains on the dragon is measured in docs/grains-speed.md.
//
// Host collision: at the start of a substep one distance query per grain
// decides whether the grain can reach the host before the substep ends (a
// bound on how far it can move); only those query the host in the
// iterations, distance and normal together (HostSdf::distance_and_normal,
// one trilinear stencil for a level set).
//
// Determinism: Gauss–Seidel runs the cells of one colour in parallel, each
// task moving only its own grains (colour_schedule.h); Jacobi is
// gather-style (grain i computes its own correction from its neighbours in a
// fixed order and writes only its own entries). Either way results are
// bit-identical whatever the thread count.
//
// Slope limit (max_slope > 0, pbd_slope_limit.cpp; off by default): a
// surface grain on a free surface steeper than max_slope slides this
// substep, its contacts with kinetic friction slide_friction only (the
// failing surface layer of a pile steeper than its repose angle), and, with
// sleep_on_steep false, does not sleep; grains inside the pile are
// untouched, except the slide_depth grains below (a thicker failing
// layer). With slide_cohesion false the failing layer's contacts do not
// cohere. Gauss–Seidel only (Jacobi ignores the limit).
//
// Avalanche projection (avalanche_angle > 0; off by default, opt-in: it
// does not yet bring piles to the angle, docs/grains.md): every
// avalanche_every substeps, and once when every grain has fallen asleep, the
// pile's free surface is projected to no steeper than the angle
// (surface_avalanche.h: top grains of over-steep columns, avalanche_cell
// radii wide, slopes measured to the columns up to avalanche_baseline away,
// dropped at the nearest column down the steepest descent that takes them);
// the moved grains start at rest and the grains around them are woken, so
// the contacts settle the new surface, or with avalanche_deposit the moved
// grains are deposited asleep where the projection put them and nothing is
// woken.
//
// Stacking (Macklin §5.3, "shock propagation"): within the contact solve,
// masses are scaled by exp(-k h / r_max), h the height above the lowest
// active grain (only ratios of neighbours' masses matter), so a grain rests
// on the ones below it almost as on the ground and piles do not creep down
// under the iterations' slow convergence.
//
// Grains are spheres of one density (mass ∝ r³). By default they do not
// rotate: a contact in the static cone moves its two grains together, so
// without more a grain could neither slide nor roll (infinite rolling
// resistance; single grains then stack into towers). Rolling resistance
// there: a grain-grain contact that one of its grains rests on alone (its
// only frictional contact) is one that grain could roll over, so its
// friction is min(μ, μr); with two or more contacts rolling is frustrated
// and sliding friction applies. Such piles stand well above atan μ, mostly
// from the stacking mass scale (docs/grains.md, "Piles against the Coulomb angle").
//
// Rotation (rotation = true, Gauss–Seidel only; Müller et al. 2020,
// "Detailed rigid body simulation with extended position based dynamics",
// §3.3-3.5): per grain an angular velocity ω (zero when asleep) and a
// rotation θ over the substep (predicted ω dt, damped like v). Friction acts
// on the relative tangential displacement of the contact points,
// (d_i - d_j) + θ_i × (-r_i n) - θ_j × (r_j n), through the generalised
// inverse masses of solid spheres (I = 2/5 m r²: 3.5 w for a tangential
// impulse at the surface); rolling resistance limits the relative rotation
// about tangent axes, a torque of at most μr r_eff times the normal impulse
// (Ai et al. 2011's rolling friction), budgeted over the substep like the
// sliding. A contact that sticks and does not roll is solved for both at
// once (a sphere on a host slope couples them). The pair's impulses are
// equal and opposite at the contact: momentum and angular momentum are
// conserved (test_rotation.cpp). A lone sphere then rolls down any slope
// steeper than atan μr at 5/7 g sin θ, and thin layers of spheres roll as
// on ball bearings (a layer that holds at 30° without rotation creeps with
// it: docs/grains.md), which is why rotation is not the default. With μr = μ
// and stacking 0 the piles stand within a few degrees of atan μ (test_pile.cpp). The
// friction of rotating grains uses their true masses (the stacking scale
// is for the normal solve only).
#pragma once

#include "grains/colour_schedule.h"
#include "grains/host_collision.h"
#include "grains/sleeper_index.h"
#include "grains/spatial_hash.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <memory>
#include <vector>

namespace snowfx::plugin::grains {

struct SolverSettings {
    glm::vec3 gravity{0.0f, -9.81f, 0.0f};  // m/s²
    int iterations = 8;                     // constraint iterations per substep, >= 1
    float static_friction = 0.6f;           // μs >= 0 (grain-grain and grain-host)
    float kinetic_friction = 0.5f;          // μk >= 0, <= μs
    float rolling_resistance = 0.1f;        // μr >= 0: see the top of this file (both models)
    float cohesion = 0.0f;                  // 0..1: stiffness of the pull between nearly touching grains
    float cohesion_range = 0.1f;            // gap (fraction of the contact distance) cohesion reaches across
    float damping = 0.0f;                   // 1/s, velocity decay rate
    float sleep_velocity = 0.0f;            // m/s: grains in contact slower than this on average ...
    float sleep_time = 0.0f;                // s: ... over this long fall asleep (stay put until woken)
    float relaxation = 1.0f;                // SOR factor ω of the averaged Jacobi corrections, (0, 2)
    float stacking = 0.3f;                  // shock propagation k >= 0: mass scale exp(-k h / r_max)
    bool gauss_seidel = true;               // false: Jacobi iterations with averaging
    bool rotation = false;                  // Gauss–Seidel: grains rotate (top of this file); Jacobi: ignored
    float max_slope = 0.0f;                 // rad in [0, π/2): surface grains on a steeper free surface slide
                                            // (0: no limit, the default; pbd_slope_limit.cpp)
    float slide_friction = 0.0f;            // μ >= 0 of a sliding (over-steep) surface grain's contacts, kinetic
                                            // only and at most μk (0: frictionless)
    float slide_damping = 0.0f;             // 1/s >= 0: extra velocity decay of a sliding surface grain
    bool sleep_on_steep = true;             // false: a grain on an over-steep free surface does not sleep
    int slide_depth = 0;                    // 0..8: the failing layer reaches this many touching grains below an
                                            // over-steep surface grain (0: the surface grains only)
    bool slide_cohesion = true;             // false: no cohesion across a contact of the failing layer
    float avalanche_angle = 0.0f;           // rad in [0, π/2): the free surface is projected to no steeper
                                            // (surface_avalanche.h; 0: off, the default)
    int avalanche_every = 24;               // >= 1: substeps between projections (and when all fall asleep)
    float avalanche_cell = 4.0f;            // > 0: the height map's column width, in largest radii
    int avalanche_baseline = 1;             // >= 1: columns over which a slope is measured
    bool avalanche_deposit = false;         // true: a moved grain is deposited asleep (its neighbours stay)
    float avalanche_pocket = 0.0f;          // >= 0: a moved grain rolls into a pocket within this many radii (0: none)
    int avalanche_passes = 512;             // >= 1: the most passes of one projection (fewer: the contacts settle
                                            // the deposit between them, pbd_avalanche.cpp)
};

// Throws plugin::InvalidArgument naming the first bad setting
// (e.g. "static_friction: expected a finite number >= 0, got -1").
void validate(const SolverSettings& s);

struct SubstepStats {
    size_t sleeping = 0;      // grains that kept their position this substep (asleep at its end)
    size_t active = 0;        // grains the substep worked on (awake, woken, or fixed obstacles)
    size_t woken = 0;         // sleepers woken at its start
    size_t contacts = 0;      // grain-grain and grain-host contacts in the last iteration
    float max_speed = 0;      // m/s after the substep
    size_t avalanched = 0;    // grain moves of the avalanche projection at its start
};

// Everything a solver carries from one substep to the next (all else is
// rebuilt every substep): a checkpoint. A solver restored from it continues
// bit-identically to the one it was taken from (test_checkpoint.cpp).
struct GrainState {
    std::vector<glm::vec3> x, v, omega;  // m, m/s, rad/s
    std::vector<float> r;                // m
    std::vector<uint8_t> asleep;
    std::vector<float> slow;         // s each grain has stayed put in contact (sleep_time)
    std::vector<glm::vec3> anchor;   // m, where that began
    float r_max = 0;  // the largest radius ever added (the stacking scale keeps it after removals)
    uint64_t substeps = 0;         // substeps run (the avalanche projection's cadence)
    bool surface_checked = false;  // all asleep, and the projection found nothing to move since
};

class GrainSolver {
public:
    // host may be null (no host collision).
    GrainSolver(const SolverSettings& settings, std::shared_ptr<const HostSdf> host);

    // radius > 0 (throws InvalidArgument "radius: ...").
    void add_grain(const glm::vec3& position, float radius, const glm::vec3& velocity = glm::vec3(0.0f));
    void reserve(size_t n);

    // One PBD step of dt seconds (dt > 0). Each grain near anything moves at
    // most its own radius per substep, which keeps it from tunnelling through
    // thin hosts and out of its neighbour list (grains in free flight take
    // their full step: top of this file); choose dt so that |v| dt < r for
    // grains in contact.
    SubstepStats substep(float dt);

    // Pushes overlapping grains apart and out of the host, with no gravity,
    // friction or cohesion, and leaves every grain at rest: the "shake" that
    // follows jittered seeding (grain_seeding.h), whose neighbours may
    // overlap. Passes (a neighbour search and `iterations` projections each,
    // the settings' count when 0) run until the worst overlap is below
    // `target` (a fraction of the contact distance) or `max_passes` ran.
    // Returns the worst remaining overlap (0: none).
    float relax_overlaps(int max_passes, int iterations = 0, float target = 0.01f);
    // The worst overlap between any two grains, as a fraction of their
    // contact distance (0: none).
    float worst_overlap();

    // Removes grains below height y (fallen off the host); keeps the order of
    // the others. Returns how many were removed.
    size_t remove_below(float y);
    // Removes grains outside the box [lo, hi] (fallen past the host's sides:
    // nothing in free fall brings them back); keeps the order of the others.
    size_t remove_outside(const glm::vec3& lo, const glm::vec3& hi);

    size_t size() const { return x_.size(); }
    const std::vector<glm::vec3>& positions() const { return x_; }
    const std::vector<glm::vec3>& velocities() const { return v_; }
    // rad/s; zero for a grain asleep (and always under the Jacobi solver,
    // whose grains do not rotate).
    const std::vector<glm::vec3>& angular_velocities() const { return omega_; }
    const std::vector<float>& radii() const { return r_; }
    const SolverSettings& settings() const { return s_; }

    // 1 for a grain asleep after the last substep.
    const std::vector<uint8_t>& asleep() const { return asleep_; }
    // 1 for a grain the last substep that moved it found on a free surface
    // steeper than max_slope (pbd_slope_limit.cpp); one entry per grain once
    // a substep has run.
    const std::vector<uint8_t>& on_steep_surface() const { return on_steep_; }

    // Checkpoints (GrainState above; pbd_solver_state.cpp). restore replaces
    // every grain; it throws InvalidArgument naming the first inconsistent
    // field (sizes that differ, a radius <= 0, a non-finite value).
    GrainState state() const;
    void restore(GrainState state);

private:
    // One density: mass ∝ r³ (add_grain, restore).
    static float inverse_mass(float r) { return 1.0f / (r * r * r); }
    // The active set's steps, in order (pbd_solver.cpp, gather_active).
    struct NeighbourReach {
        float margin;  // m, beyond contact: cohesion's reach plus the iterations' corrections
        float reach;   // m, 2 r_max + margin: the neighbour hash's cell
    };
    NeighbourReach neighbour_reach() const;
    bool gather_active(float dt);
    void choose_active_ids(float dt, float reach);
    void cells_of_predictions(const std::vector<uint32_t>& grains, float dt, bool sweeps);
    void copy_active(float dt);
    void wake_sleepers(float dt, const NeighbourReach& nr);
    void build_neighbour_lists(const NeighbourReach& nr);
    void prepare_host_queries();
    void sort_active_by_cell();
    // Grain i's step under gravity and damping alone (no guard), and capped
    // at its radius (the tunnelling guard).
    glm::vec3 free_step(uint32_t i, float dt) const;
    glm::vec3 capped_step(uint32_t i, float dt) const;
    // Free flight (the top of this file; pbd_solver.cpp).
    void choose_free_flights(float dt, float margin);
    bool host_clear_along(uint32_t a, const glm::vec3& step) const;
    bool grains_clear_along(uint32_t a, const glm::vec3& step, float other_step, float dt, float margin,
                            const uint8_t* fast) const;
    void scale_masses(float r_max);
    // Host contact of active grain a at displacement d (both solvers).
    glm::vec3 collide_host(uint32_t a, glm::vec3 d);
    // True when grain a, displaced by d from where the substep started,
    // cannot be within touching distance of the host, so the host query can
    // be skipped with the same result. A distance field changes by at most
    // |d| over d; a trilinearly sampled one by at most √3 |d| (each
    // component of its gradient is a convex combination of 1-Lipschitz
    // sample differences); 2 |d| leaves a margin. Measured on the dragon at
    // 1M grains: the host queries were a quarter of a substep.
    // Defined in pbd_solver_detail.h.
    inline bool host_out_of_reach(uint32_t a, const glm::vec3& d) const;
    // Removes the grains whose position drop(x) is true; keeps the others' order.
    template <class Drop>
    size_t remove_grains(Drop&& drop);
    // Jacobi (pbd_jacobi.cpp).
    void solve_jacobi();
    void solve_contacts();
    void apply_and_collide();
    void solve_friction();
    // Gauss–Seidel per colour (pbd_gauss_seidel.cpp).
    void solve_gauss_seidel();
    void find_mirrors();
    glm::vec3 take_reactions(uint32_t a, glm::vec3& turn);
    void relax_grain(uint32_t a, float cohesion);
    bool frictional_contact(uint32_t i, uint32_t k, const glm::vec3& di, float& lam, glm::vec3& nrm) const;
    void grain_friction(uint32_t i, glm::vec3& di, glm::vec3& ti);
    void host_friction(uint32_t i, glm::vec3& di, glm::vec3& ti);
    void friction_without_rotation(uint32_t i, glm::vec3& di);
    SubstepStats finish(float dt);
    // The avalanche projection (pbd_avalanche.cpp): returns the grains moved.
    size_t avalanche();
    uint64_t substeps_ = 0;
    bool surface_checked_ = false;

    SolverSettings s_;
    std::shared_ptr<const HostSdf> host_;
    // Per grain: position, velocity, angular velocity, radius, inverse
    // mass, asleep flag.
    std::vector<glm::vec3> x_, v_, omega_;
    std::vector<float> r_, w_;
    std::vector<uint8_t> asleep_;
    std::vector<float> slow_;         // s in contact within the sleep ball
    std::vector<glm::vec3> anchor_;   // the ball's centre
    float r_max_ = 0;
    // The awake grains in index order, and the sleepers by cell (cells of
    // one neighbour reach; 0 until a substep needs it).
    std::vector<uint32_t> awake_ids_;
    SleeperIndex sleepers_;
    void rebuild_sleep_sets(float cell);

    // The active set of this substep (see the top of this file): ids_[a] is
    // the grain of active slot a, in the neighbour hash's spatial order
    // (sort_active_by_cell); moves_[a] is 1
    // for a grain that moves this substep (awake or woken), 0 for a fixed
    // sleeper. Everything below is indexed by active slot.
    std::vector<uint32_t> ids_;
    std::vector<uint8_t> moves_, awake_;
    // x: positions; d: displacement over the current substep (the
    // prediction minus x, corrected by the iterations); p = x + d, used only
    // for the neighbour search and mass scaling (a free-flying grain keeps
    // its capped prediction there: it has no contacts).
    std::vector<glm::vec3> x_a_, p_, d_, delta_;
    // Gauss–Seidel: rotation over the current substep (axis times angle,
    // predicted ω dt).
    std::vector<glm::vec3> theta_;
    // Radius, inverse mass scaled for stacking (the contact solve) and true
    // inverse mass (Gauss–Seidel friction); both 0 for a fixed sleeper.
    std::vector<float> r_a_, w_stack_, w_a_;
    std::vector<uint32_t> count_, friction_count_;
    // Per neighbour slot (parallel to nbr_.list): this iteration's
    // penetration, the normal correction applied over the substep (λ) and
    // the tangential correction spent from the friction budget.
    // Gauss–Seidel: also the rolling budget spent (roll_spent_).
    std::vector<float> depth_, lambda_, spent_, roll_spent_;
    // Per active grain: the host contact's normal, λ and spent friction
    // (and, Gauss–Seidel, rolling) budget.
    std::vector<glm::vec3> host_normal_;
    std::vector<float> host_depth_, host_lambda_, host_spent_, host_roll_spent_;
    // Per active grain: the factors from friction request to applied
    // correction of its grain contacts and of its host contact (solve_friction).
    std::vector<float> friction_weight_, host_weight_;
    std::vector<uint8_t> touching_;
    // On a free surface steeper than max_slope this substep (pbd_slope_limit.cpp):
    // no friction, no sleep.
    std::vector<uint8_t> steep_;
    std::vector<uint8_t> on_steep_;  // per grain: steep_ of the last substep that moved it
    void mark_steep();
    // May touch the host this substep (its distance at the start leaves less
    // than a substep's reach); the others skip the host queries.
    std::vector<uint8_t> near_host_;
    std::vector<float> host_start_;  // the host distance at the substep's start (near_host_ grains)
    // Cells (of one neighbour reach) holding an awake (or woken) grain's
    // prediction: sorted unique keys.
    std::vector<uint64_t> centres_;
    // Per grain: woken this substep (set in wake_sleepers, cleared in
    // finish); and whether this substep woke any (the hash is then rebuilt).
    std::vector<uint8_t> woken_;
    bool woke_ = false;
    SpatialHash hash_;
    NeighbourLists nbr_;
    // Gauss–Seidel: each slot's partner slot (the same contact seen from
    // the other grain), and the sweep order.
    std::vector<uint32_t> mirror_;
    ColourSchedule schedule_;
    // Gauss–Seidel reactions: per slot, the corrections (displacement and
    // rotation) the partner has left for the slot's grain and it has not
    // taken yet.
    std::vector<glm::vec3> reaction_, reaction_turn_;
};

}  // namespace snowfx::plugin::grains
