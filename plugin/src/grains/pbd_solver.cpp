// The PBD grain solver (see pbd_solver.h for the algorithm and references).
#include "grains/pbd_solver.h"

#include "abi/generator.h"
#include "grains/pbd_solver_detail.h"
#include "snowfx/common/constants.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace snowfx::plugin::grains {
namespace {

using plugin::InvalidArgument;
using detail::for_grains;

using detail::kMaxFreeStep;
// Free flight's host check: at most this many distance queries along a sweep.
constexpr int kMaxHostQueries = 32;

std::string str(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

void require(bool ok, const char* name, const char* expected, double got) {
    if (!ok) throw InvalidArgument(std::string(name) + ": expected " + expected + ", got " + str(got));
}

}  // namespace

void validate(const SolverSettings& s) {
    auto finite = [](float v) { return std::isfinite(v); };
    require(finite(s.gravity.x) && finite(s.gravity.y) && finite(s.gravity.z), "gravity", "a finite vector",
            double(s.gravity.x + s.gravity.y + s.gravity.z));
    require(s.iterations >= 1, "iterations", "an integer >= 1", s.iterations);
    require(finite(s.static_friction) && s.static_friction >= 0, "static_friction", "a finite number >= 0",
            s.static_friction);
    require(finite(s.kinetic_friction) && s.kinetic_friction >= 0, "kinetic_friction", "a finite number >= 0",
            s.kinetic_friction);
    require(s.kinetic_friction <= s.static_friction, "kinetic_friction", "a value <= static_friction",
            s.kinetic_friction);
    require(finite(s.cohesion) && s.cohesion >= 0 && s.cohesion <= 1, "cohesion", "a number in [0, 1]",
            s.cohesion);
    require(finite(s.cohesion_range) && s.cohesion_range >= 0 && s.cohesion_range <= 1, "cohesion_range",
            "a number in [0, 1]", s.cohesion_range);
    require(finite(s.damping) && s.damping >= 0, "damping", "a finite number >= 0 (1/s)", s.damping);
    require(finite(s.sleep_velocity) && s.sleep_velocity >= 0, "sleep_threshold", "a finite number >= 0 (m/s)",
            s.sleep_velocity);
    require(finite(s.sleep_time) && s.sleep_time >= 0, "sleep_time", "a finite number >= 0 (s)", s.sleep_time);
    require(finite(s.rolling_resistance) && s.rolling_resistance >= 0, "rolling_resistance", "a finite number >= 0",
            s.rolling_resistance);
    require(finite(s.stacking) && s.stacking >= 0, "stacking", "a finite number >= 0", s.stacking);
    require(finite(s.relaxation) && s.relaxation > 0 && s.relaxation < 2, "relaxation", "a number in (0, 2)",
            s.relaxation);
    require(finite(s.max_slope) && s.max_slope >= 0 && s.max_slope < float(common::kPi) / 2, "max_slope",
            "radians in [0, pi/2)", s.max_slope);
    require(finite(s.slide_friction) && s.slide_friction >= 0, "slide_friction", "a finite number >= 0",
            s.slide_friction);
    require(s.slide_depth >= 0 && s.slide_depth <= 8, "slide_depth", "an integer in [0, 8]", float(s.slide_depth));
    require(finite(s.slide_damping) && s.slide_damping >= 0, "slide_damping", "a finite number >= 0 (1/s)",
            s.slide_damping);
    require(finite(s.avalanche_angle) && s.avalanche_angle >= 0 && s.avalanche_angle < snowfx::common::kPiF / 2,
            "avalanche_angle", "radians in [0, pi/2)", s.avalanche_angle);
    require(s.avalanche_every >= 1, "avalanche_every", "an integer >= 1", float(s.avalanche_every));
    require(finite(s.avalanche_cell) && s.avalanche_cell > 0, "avalanche_cell", "a finite number > 0 (radii)",
            s.avalanche_cell);
    require(s.avalanche_baseline >= 1 && s.avalanche_baseline <= 16, "avalanche_baseline", "an integer in [1, 16]",
            float(s.avalanche_baseline));
    require(finite(s.avalanche_pocket) && s.avalanche_pocket >= 0 && s.avalanche_pocket < 2, "avalanche_pocket",
            "a finite number in [0, 2) (radii)", s.avalanche_pocket);
    require(s.avalanche_passes >= 1, "avalanche_passes", "an integer >= 1", float(s.avalanche_passes));
}

GrainSolver::GrainSolver(const SolverSettings& settings, std::shared_ptr<const HostSdf> host)
    : s_(settings), host_(std::move(host)) {
    validate(s_);
}

void GrainSolver::reserve(size_t n) {
    x_.reserve(n), v_.reserve(n), omega_.reserve(n), r_.reserve(n), w_.reserve(n), asleep_.reserve(n);
    slow_.reserve(n), anchor_.reserve(n);
}

void GrainSolver::add_grain(const glm::vec3& position, float radius, const glm::vec3& velocity) {
    require(std::isfinite(radius) && radius > 0, "radius", "a finite number > 0 (m)", radius);
    require(std::isfinite(position.x) && std::isfinite(position.y) && std::isfinite(position.z), "position",
            "finite coordinates", double(position.x + position.y + position.z));
    x_.push_back(position);
    v_.push_back(velocity);
    omega_.push_back(glm::vec3(0.0f));
    r_.push_back(radius);
    w_.push_back(inverse_mass(radius));
    asleep_.push_back(0);
    slow_.push_back(0.0f);
    anchor_.push_back(position);
    awake_ids_.push_back(uint32_t(x_.size() - 1));
    r_max_ = std::max(r_max_, radius);
}

glm::vec3 GrainSolver::free_step(uint32_t i, float dt) const {
    const float keep = std::max(0.0f, 1.0f - s_.damping * dt);
    glm::vec3 v = (v_[i] + s_.gravity * dt) * keep;
    return v * dt;
}

namespace {

// Whether two grains moving linearly over the substep, `rel` apart at its
// start (one minus the other) with relative step `u`, come closer than gap.
bool approaches(const glm::vec3& rel, const glm::vec3& u, float gap) {
    const float uu = glm::dot(u, u);
    const float t = uu > 0 ? std::clamp(-glm::dot(rel, u) / uu, 0.0f, 1.0f) : 0.0f;
    const glm::vec3 c = rel + t * u;
    return glm::dot(c, c) < gap * gap;
}

}  // namespace

// Free flight (the top of pbd_solver.h): an awake grain whose full step
// exceeds the tunnelling guard, with no neighbour at its capped prediction
// (a cheap first filter: grains in a clump keep the guard), takes its full
// step when neither the host nor another grain can be touched along the
// sweep. Every grain is decided from the state before any decision (the
// capped predictions, and for the other candidates both their steps), so
// the result depends on neither the order nor the thread count. A free
// grain has no contacts this substep: it keeps p_ (the capped prediction
// it is hashed and scheduled at) and an empty neighbour list, and nobody
// lists it; its host queries are skipped (near_host_ = 0).
void GrainSolver::choose_free_flights(float dt, float margin) {
    const size_t m = ids_.size();
    const float reach = 2 * r_max_ + margin;
    std::vector<uint8_t> fast(m);
    for_grains(m, [&](size_t a) {
        const float len = glm::length(free_step(ids_[a], dt));
        fast[a] = awake_[a] && nbr_.offset[a] == nbr_.offset[a + 1] && len > r_a_[a] && len <= kMaxFreeStep * reach;
    });
    // The candidates in index order with their full steps (fast grains are
    // few: the decisions below run over them alone), and the two longest
    // steps (a max: order-independent), so each search grows by no more than
    // the longest step of the others.
    std::vector<uint32_t> candidates;
    std::vector<glm::vec3> steps;
    float first = -1, second = -1;
    for (size_t a = 0; a < m; ++a) {
        if (!fast[a]) continue;
        candidates.push_back(uint32_t(a));
        steps.push_back(free_step(ids_[a], dt));
        const float len = glm::length(steps.back());
        if (len > first) second = first, first = len;
        else if (len > second) second = len;
    }
    if (candidates.empty()) return;
    std::vector<uint8_t> fly(candidates.size());
    for_grains(candidates.size(), [&](size_t c) {
        const uint32_t a = candidates[c];
        const float len = glm::length(steps[c]), others = len == first ? second : first;
        fly[c] = host_clear_along(a, steps[c]) &&
                 grains_clear_along(a, steps[c], std::min(len, others), dt, margin, fast.data());
    });
    // Applied only after every decision: the tests read the others' d_.
    for (size_t c = 0; c < candidates.size(); ++c) {
        if (!fly[c]) continue;
        d_[candidates[c]] = steps[c];
        near_host_[candidates[c]] = 0;
    }
}

// The host field stays above touching distance along active grain a's
// sweep `step`: a march from the start (host_start_), each query clearing
// the stretch over which a 2-Lipschitz field (the trilinear level set's
// bound, as in host_out_of_reach) cannot fall to touching. A narrow band's
// background reads the band's width, not the distance, so strides are then
// about (band - r) / 2: the generator's 3 r band needs one query per radius
// of the sweep. Past kMaxHostQueries the grain keeps the guard.
bool GrainSolver::host_clear_along(uint32_t a, const glm::vec3& step) const {
    if (!host_) return true;
    const float touch = r_a_[a] * (1 + detail::kTouch), len = glm::length(step);
    float t = 0, dist = host_start_[a];
    for (int q = 0; q < kMaxHostQueries; ++q) {
        const float stride = 0.5f * (dist - touch);
        if (!(stride > 0)) return false;
        t += stride;
        if (t >= len) return true;
        dist = host_->distance(x_a_[a] + step * (t / len));
    }
    return false;
}

// No other grain can come within r_a + r_j + margin (contact, cohesion and
// neighbour range) of active grain a while it sweeps `step`: the closest
// approach of the two linear motions, the other moving by its prediction
// d_j or, if it is a free-flight candidate too, by its full step. The search
// reads hash_ (built on the capped predictions p, cells of one reach): a
// grain moving at most r_max (a capped step) that can come that close is
// hashed within reach + r_max of the sweep; a candidate moving by its full
// step, no longer than a's and than `other_step` (the longest of the other
// candidates'), within reach + that step; a faster one finds a in its own
// test (the pair's test is symmetric) and stays capped if they could meet.
bool GrainSolver::grains_clear_along(uint32_t a, const glm::vec3& step, float other_step, float dt, float margin,
                                     const uint8_t* fast) const {
    const float reach = 2 * r_max_ + margin;
    const float grow = reach + std::max(r_max_, other_step);
    const glm::vec3 xa = x_a_[a];
    const glm::ivec3 c0 = hash_.cell_of(glm::min(xa, xa + step) - grow);
    const glm::ivec3 c1 = hash_.cell_of(glm::max(xa, xa + step) + grow);
    const float cell = hash_.cell_size();
    bool clear = true;
    auto test = [&](uint32_t slot) {
        const uint32_t j = hash_.grain(slot);
        if (j == a || !clear) return;
        const glm::vec3 rel = xa - x_a_[j];
        const float gap = r_a_[a] + r_a_[j] + margin;
        if (approaches(rel, step - d_[j], gap) ||
            (fast[j] && approaches(rel, step - free_step(ids_[j], dt), gap)))
            clear = false;
    };
    // Blocks of 3 x 3 x 3 cells (one candidate query each, around the
    // block's centre cell) tiling the box of cells around the sweep.
    for (int z = c0.z + 1; z - 1 <= c1.z && clear; z += 3)
        for (int y = c0.y + 1; y - 1 <= c1.y && clear; y += 3)
            for (int x = c0.x + 1; x - 1 <= c1.x && clear; x += 3)
                hash_.for_each_candidate_slot((glm::vec3(float(x), float(y), float(z)) + 0.5f) * cell, test);
    return clear;
}

// The host contact of active grain a displaced by d: pushed out in full
// (the host takes no share), λ accumulated, and the contact remembered for
// friction while within kTouch of touching. Returns the new displacement.
glm::vec3 GrainSolver::collide_host(uint32_t a, glm::vec3 d) {
    host_depth_[a] = -1;
    if (!near_host_[a] || host_out_of_reach(a, d)) return d;
    glm::vec3 nrm;
    const float depth = r_a_[a] - host_->distance_and_normal(x_a_[a] + d, nrm);
    if (depth > -detail::kTouch * r_a_[a]) {
        if (depth > 0) {
            d += depth * nrm;
            host_lambda_[a] += depth;
        }
        host_depth_[a] = std::max(depth, 0.0f);
        host_normal_[a] = nrm;
        touching_[a] = 1;
    }
    return d;
}

SubstepStats GrainSolver::finish(float dt) {
    const float ball = s_.sleep_velocity * std::max(s_.sleep_time, dt), ball2 = ball * ball;
    const float inv_dt = 1.0f / dt;
    const size_t m = ids_.size();
    on_steep_.resize(size(), 0);
    for_grains(m, [&](size_t a) {
        if (!moves_[a]) return;
        const uint32_t i = ids_[a];
        on_steep_[i] = steep_[a];
        glm::vec3 v = d_[a] * inv_dt;
        // Asleep once in contact and within a ball of radius sleep_velocity x
        // sleep_time around where it last left one, for sleep_time: a grain
        // that jitters or creeps slower than the threshold on average falls
        // asleep, one that slides or accelerates leaves its ball and starts
        // again (sleep_time 0: asleep as soon as slower than the threshold).
        // A woken grain keeps its count: it sleeps again at once if it stays
        // within its ball, so a wake does not spread through a resting pile,
        // but it keeps the push it took (a grain pushed on by a slow
        // neighbour substep after substep is carried along, and wakes the
        // others once it has left its ball).
        // A sliding surface grain (pbd_slope_limit.cpp) loses speed to its
        // slide and, unless sleep_on_steep, does not sleep there.
        if (steep_[a]) v *= std::max(0.0f, 1.0f - s_.slide_damping * dt);
        const glm::vec3 to = x_a_[a] + d_[a];
        const glm::vec3 drift = to - anchor_[i];
        if (touching_[a] && glm::dot(drift, drift) < ball2 && (s_.sleep_on_steep || !steep_[a])) {
            slow_[i] += dt;
            if (slow_[i] >= s_.sleep_time) {
                v_[i] = omega_[i] = glm::vec3(0.0f);
                asleep_[i] = 1;  // keeps x until woken
                if (!awake_[a]) x_[i] = to;
                return;
            }
        } else {
            slow_[i] = 0;
            anchor_[i] = to;
        }
        asleep_[i] = 0;
        v_[i] = v;
        omega_[i] = theta_[a] * inv_dt;
        x_[i] += d_[a];
    });
    for_grains(m, [&](size_t a) { woken_[ids_[a]] = 0; });
    // The awake list and the sleepers' index follow the substep's outcome.
    awake_ids_.clear();
    for (size_t a = 0; a < m; ++a) {
        if (!moves_[a]) continue;
        const uint32_t i = ids_[a];
        if (!asleep_[i]) awake_ids_.push_back(i);
        if (sleepers_.cell() == 0) continue;
        if (!awake_[a] && !asleep_[i]) sleepers_.erase(i, x_a_[a]);  // woken and moving
        else if (awake_[a] && asleep_[i]) sleepers_.insert(i, x_[i]);
        else if (!awake_[a] && sleepers_.key(x_[i]) != sleepers_.key(x_a_[a])) {  // woken, pushed, asleep
            sleepers_.erase(i, x_a_[a]);
            sleepers_.insert(i, x_[i]);
        }
    }
    tbb::parallel_sort(awake_ids_.begin(), awake_ids_.end());  // unique ids: the same for any thread count
    SubstepStats st;
    st.active = m;
    size_t moved = 0;
    for (size_t a = 0; a < m; ++a) {
        if (!moves_[a]) continue;
        const uint32_t i = ids_[a];
        moved += !asleep_[i];
        st.woken += !awake_[a];
        st.contacts += count_[a];
        st.max_speed = std::max(st.max_speed, glm::length(v_[i]));
    }
    st.sleeping = size() - moved;
    return st;
}

void GrainSolver::scale_masses(float r_max) {
    const size_t m = ids_.size();
    // The true inverse masses: only rotating grains' friction uses them.
    if (s_.rotation && s_.gauss_seidel) {
        w_a_.resize(m);
        for_grains(m, [&](size_t a) { w_a_[a] = moves_[a] ? w_[ids_[a]] : 0.0f; });
    } else {
        w_a_.clear();
    }
    if (s_.stacking == 0 || glm::length(s_.gravity) == 0) {
        for_grains(m, [&](size_t a) { w_stack_[a] = moves_[a] ? w_[ids_[a]] : 0.0f; });
        return;
    }
    // Only height differences between grains in contact matter (the shares
    // are ratios); the lowest active grain keeps the exponents in range.
    const glm::vec3 up = -glm::normalize(s_.gravity);
    float low = std::numeric_limits<float>::max();
    for (auto& p : p_) low = std::min(low, glm::dot(p, up));
    const float k = s_.stacking / r_max;
    for_grains(m, [&](size_t a) {
        // Inverse mass grows with height; capped so floats stay finite.
        // Fixed sleepers: zero (they do not move).
        w_stack_[a] = moves_[a] ? w_[ids_[a]] * std::exp(std::min(k * (glm::dot(p_[a], up) - low), 60.0f)) : 0.0f;
    });
}

SubstepStats GrainSolver::substep(float dt) {
    require(std::isfinite(dt) && dt > 0, "dt", "a finite time step > 0 (s)", dt);
    if (size() == 0) return {};
    const size_t avalanched = avalanche();
    ++substeps_;
    if (!gather_active(dt)) {
        SubstepStats st;
        st.sleeping = size();
        return st;
    }
    const size_t slots = nbr_.list.size();
    depth_.assign(slots, -1.0f);
    lambda_.assign(slots, 0.0f);
    spent_.assign(slots, 0.0f);
    if (s_.rotation && s_.gauss_seidel)
        roll_spent_.assign(slots, 0.0f);
    else
        roll_spent_.clear();  // rolling budgets exist only for rotating grains
    scale_masses(r_max_);
    if (s_.gauss_seidel)
        solve_gauss_seidel();
    else
        solve_jacobi();
    SubstepStats st = finish(dt);
    st.avalanched = avalanched;
    return st;
}

float GrainSolver::worst_overlap() {
    if (size() == 0) return 0;
    find_neighbours(x_, r_, 0.0f, hash_, nbr_);
    std::vector<float> worst(size(), 0.0f);
    for_grains(size(), [&](size_t i) {
        for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
            const uint32_t j = nbr_.list[k];
            const float rest = r_[i] + r_[j];
            worst[i] = std::max(worst[i], (rest - glm::length(x_[i] - x_[j])) / rest);
        }
    });
    return *std::max_element(worst.begin(), worst.end());
}

float GrainSolver::relax_overlaps(int max_passes, int iterations, float target) {
    const SolverSettings keep = s_;
    const uint64_t substeps = substeps_;
    s_.gravity = glm::vec3(0.0f);
    s_.avalanche_angle = 0;
    s_.static_friction = s_.kinetic_friction = s_.cohesion = 0;
    s_.damping = s_.sleep_velocity = s_.stacking = 0;
    if (iterations > 0) s_.iterations = iterations;
    std::fill(v_.begin(), v_.end(), glm::vec3(0.0f));
    std::fill(omega_.begin(), omega_.end(), glm::vec3(0.0f));
    std::fill(asleep_.begin(), asleep_.end(), uint8_t(0));
    std::fill(slow_.begin(), slow_.end(), 0.0f);
    anchor_ = x_;
    rebuild_sleep_sets(0);
    // At rest the prediction is x itself: each pass is pure projection, and
    // the velocities it leaves (the pushes over dt) are discarded. Passes
    // stop once the worst overlap is below the target: an overlap left at
    // the start is pushed apart in the first substep, and that push becomes
    // velocity (seeds at 1M grains kept up to 17 % after a fixed 4 passes).
    float worst = worst_overlap();
    for (int k = 0; k < max_passes && worst >= target; ++k) {
        substep(1.0f);
        std::fill(v_.begin(), v_.end(), glm::vec3(0.0f));
        worst = worst_overlap();
    }
    s_ = keep;
    substeps_ = substeps;
    std::fill(v_.begin(), v_.end(), glm::vec3(0.0f));
    std::fill(omega_.begin(), omega_.end(), glm::vec3(0.0f));
    std::fill(asleep_.begin(), asleep_.end(), uint8_t(0));
    std::fill(slow_.begin(), slow_.end(), 0.0f);
    anchor_ = x_;
    rebuild_sleep_sets(0);
    return worst;
}

template <class Drop>
size_t GrainSolver::remove_grains(Drop&& drop) {
    size_t out = 0;
    for (size_t i = 0; i < size(); ++i) {
        if (drop(x_[i])) continue;
        x_[out] = x_[i], v_[out] = v_[i], omega_[out] = omega_[i];
        r_[out] = r_[i], w_[out] = w_[i], asleep_[out] = asleep_[i], slow_[out] = slow_[i];
        anchor_[out] = anchor_[i];
        if (i < on_steep_.size()) on_steep_[out] = on_steep_[i];
        ++out;
    }
    size_t removed = size() - out;
    x_.resize(out), v_.resize(out), omega_.resize(out), r_.resize(out), w_.resize(out), asleep_.resize(out);
    slow_.resize(out), anchor_.resize(out);
    if (on_steep_.size() > out) on_steep_.resize(out);
    if (removed) rebuild_sleep_sets(sleepers_.cell());
    return removed;
}

size_t GrainSolver::remove_outside(const glm::vec3& lo, const glm::vec3& hi) {
    return remove_grains([&](const glm::vec3& p) {
        return p.x < lo.x || p.y < lo.y || p.z < lo.z || p.x > hi.x || p.y > hi.y || p.z > hi.z;
    });
}

size_t GrainSolver::remove_below(float y) {
    return remove_grains([&](const glm::vec3& p) { return p.y < y; });
}

}  // namespace snowfx::plugin::grains
