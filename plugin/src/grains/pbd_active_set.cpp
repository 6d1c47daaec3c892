// The solver's active set (pbd_solver.h, "Sleeping grains cost (almost)
// nothing"): which grains a substep works on, their compact copies,
// predictions and neighbour lists. gather_active runs the steps in order.
#include "grains/pbd_solver.h"

#include "grains/pbd_solver_detail.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace snowfx::plugin::grains {

using detail::for_grains;
using detail::kMaxFreeStep;

void GrainSolver::rebuild_sleep_sets(float cell) {
    awake_ids_.clear();
    for (size_t i = 0; i < size(); ++i)
        if (!asleep_[i]) awake_ids_.push_back(uint32_t(i));
    sleepers_.reset(cell);
    if (cell > 0)
        for (size_t i = 0; i < size(); ++i)
            if (asleep_[i]) sleepers_.insert(uint32_t(i), x_[i]);
}

// Neighbour reach (NeighbourReach in pbd_solver.h): the margin covers
// cohesion's reach and the corrections made during the iterations (Macklin §4).
GrainSolver::NeighbourReach GrainSolver::neighbour_reach() const {
    NeighbourReach nr;
    nr.margin = 2 * r_max_ * s_.cohesion_range * (s_.cohesion > 0) + 0.5f * r_max_;
    nr.reach = 2 * r_max_ + nr.margin;
    return nr;
}

// Grain i's step under gravity and damping, capped at its radius (the
// tunnelling guard; lifted for free flight in choose_free_flights).
glm::vec3 GrainSolver::capped_step(uint32_t i, float dt) const {
    glm::vec3 step = free_step(i, dt);
    float len = glm::length(step);
    if (len > r_[i]) step *= r_[i] / len;
    return step;
}

// Chooses this substep's active set (awake grains, sleepers woken by them,
// sleepers close enough to be obstacles), copies it into the compact arrays,
// predicts the movers and builds their neighbour lists. Returns false when
// every grain is asleep (nothing to do).
bool GrainSolver::gather_active(float dt) {
    if (awake_ids_.empty()) return false;
    const NeighbourReach nr = neighbour_reach();
    choose_active_ids(dt, nr.reach);
    copy_active(dt);
    wake_sleepers(dt, nr);
    build_neighbour_lists(nr);
    prepare_host_queries();
    choose_free_flights(dt, nr.margin);
    mark_steep();
    return true;
}

// ids_: the awake grains and the sleepers within one neighbour reach of an
// awake grain's prediction (the ones that may be woken or be its obstacles),
// in grain order: the sleepers in the 27 index cells (of side one reach)
// around each awake grain's predicted cell. The sleepers a woken grain needs
// as obstacles are added once the wakes are known (wake_sleepers). Every
// other sleeper costs nothing.
void GrainSolver::choose_active_ids(float dt, float reach) {
    ids_.clear();
    if (sleepers_.cell() != reach) rebuild_sleep_sets(reach);
    if (sleepers_.size() == 0) {
        ids_ = awake_ids_;
        return;
    }
    cells_of_predictions(awake_ids_, dt, true);
    std::vector<uint32_t> near;
    sleepers_.gather_around(centres_, near);
    ids_.resize(awake_ids_.size() + near.size());
    std::merge(awake_ids_.begin(), awake_ids_.end(), near.begin(), near.end(), ids_.begin());
}

// centres_: the index cells (of side one reach) the given grains'
// predictions lie in, as sorted unique keys; the 27 cells around them hold
// every point within one reach of a prediction. In parallel: each grain's
// key in its own slot, then a parallel sort (of unique values after the
// erase, so the same whatever the thread count).
void GrainSolver::cells_of_predictions(const std::vector<uint32_t>& grains, float dt, bool sweeps) {
    const float reach = sleepers_.cell();
    centres_.resize(grains.size());
    tbb::enumerable_thread_specific<std::vector<uint64_t>> swept;
    for_grains(grains.size(), [&](size_t g) {
        const uint32_t i = grains[g];
        centres_[g] = sleepers_.key(x_[i] + capped_step(i, dt));
        if (!sweeps) return;
        // A grain that may fly free sweeps its full step: the sleepers
        // within 1.5 reach of all of it take part too (choose_free_flights
        // looks that far along the sweep). Samples at most a reach apart
        // put each of them within 1.6 reach of one: two cells around it.
        const glm::vec3 full = free_step(i, dt);
        const float len = glm::length(full);
        if (len > r_[i] && len <= kMaxFreeStep * reach) {
            std::vector<uint64_t>& mine = swept.local();
            const int k = int(std::ceil(len / reach));
            for (int t = 0; t <= k; ++t) {
                const glm::ivec3 c = sleepers_.cell_of(x_[i] + full * (float(t) / float(k)));
                for (int dx = -1; dx <= 1; ++dx)
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dz = -1; dz <= 1; ++dz) mine.push_back(SleeperIndex::key(c + glm::ivec3(dx, dy, dz)));
            }
        }
    });
    for (const auto& v : swept) centres_.insert(centres_.end(), v.begin(), v.end());
    tbb::parallel_sort(centres_.begin(), centres_.end());
    centres_.erase(std::unique(centres_.begin(), centres_.end()), centres_.end());
}

// The compact per-slot arrays of ids_: movers (awake, or woken this
// substep: woken_) predicted, sleepers at rest.
void GrainSolver::copy_active(float dt) {
    const size_t m = ids_.size();
    const float keep = std::max(0.0f, 1.0f - s_.damping * dt);
    x_a_.resize(m), p_.resize(m), d_.resize(m), delta_.resize(m), theta_.resize(m), r_a_.resize(m), w_stack_.resize(m);
    count_.resize(m), friction_count_.resize(m), moves_.resize(m), awake_.resize(m), touching_.resize(m);
    host_normal_.resize(m), host_depth_.resize(m), host_lambda_.resize(m), host_spent_.resize(m);
    host_roll_spent_.resize(m);
    near_host_.resize(m), host_start_.resize(m), friction_weight_.resize(m), host_weight_.resize(m);
    woken_.resize(size(), 0);
    for_grains(m, [&](size_t a) {
        const uint32_t i = ids_[a];
        x_a_[a] = x_[i], r_a_[a] = r_[i];
        awake_[a] = !asleep_[i];
        moves_[a] = awake_[a] || woken_[i];
        d_[a] = moves_[a] ? capped_step(i, dt) : glm::vec3(0.0f);
        // Rotation: damped like the velocity (sleepers have none).
        theta_[a] = moves_[a] ? omega_[i] * (keep * dt) : glm::vec3(0.0f);
        p_[a] = x_a_[a] + d_[a];
    });
}

// The wake rule, with hysteresis (docs/grains.md, "Sleeping"). A sleeper
// within neighbour reach of an awake grain's prediction wakes when
//   - that grain moves by the sleep rule's own measure: its sleep clock is
//     not running (slow_ 0: it left its ball last substep, touches nothing,
//     or is in a failing layer that may not sleep), so a grain settling
//     inside its ball, about to sleep, wakes nobody; or
//   - it loads the sleeper: their predictions overlap so that the sleeper's
//     share of the push (by mass) exceeds one substep of gravity, g dt² (the
//     most a grain resting on it presses), plus the sleep threshold's step
//     v_sleep dt. A grain striking the sleeper restarts its own ball every
//     other substep, so this, not its clock, is what wakes the sleeper the
//     substep the two meet (else the sleeper is a fixed wall that stops it).
// A woken grain moves from rest this substep, with one substep of gravity
// (the margin covers it), and keeps its sleep count. The sleepers within
// reach of a woken grain, which choose_active_ids may not have gathered,
// join the active set as its obstacles.
void GrainSolver::wake_sleepers(float dt, const NeighbourReach& nr) {
    const size_t m = ids_.size();
    if (m == awake_ids_.size()) return;  // no sleeper near
    hash_.build(p_, std::max(nr.reach, 1e-6f));
    hash_.pack(p_, r_a_);
    std::vector<uint8_t> asleep_near(m);
    for_grains(m, [&](size_t a) { asleep_near[a] = !awake_[a]; });
    neighbour_lists(hash_, p_, r_a_, nr.margin, asleep_near.data(), nbr_);
    const float push_limit = s_.sleep_velocity * dt + glm::length(s_.gravity) * dt * dt;
    std::vector<uint8_t> wake(m, 0);
    for_grains(m, [&](size_t a) {
        if (awake_[a]) return;
        const uint32_t i = ids_[a];
        for (uint32_t k = nbr_.offset[a], e = nbr_.offset[a + 1]; k < e; ++k) {
            const uint32_t b = nbr_.list[k];
            if (!awake_[b]) continue;
            const uint32_t j = ids_[b];
            // Differences of nearby positions: exact far from the origin.
            const float overlap = r_a_[a] + r_a_[b] - glm::length((x_a_[a] - x_a_[b]) - d_[b]);
            if (overlap * (w_[i] / (w_[i] + w_[j])) > push_limit) {
                wake[a] = 1;
                return;
            }
            if (slow_[j] == 0) {
                wake[a] = 1;
                return;
            }
        }
    });
    std::vector<uint32_t> woken;
    for (size_t a = 0; a < m; ++a)
        if (wake[a]) woken.push_back(ids_[a]), woken_[ids_[a]] = wake[a];
    if (woken.empty()) return;
    // The woken grains' obstacles: sleepers within reach of their predictions.
    cells_of_predictions(woken, dt, false);
    std::vector<uint32_t> near;
    sleepers_.gather_around(centres_, near);
    std::vector<uint32_t> merged;
    merged.reserve(m + near.size());
    std::set_union(ids_.begin(), ids_.end(), near.begin(), near.end(), std::back_inserter(merged));
    ids_.swap(merged);
    copy_active(dt);
    woke_ = true;
}

// The movers' neighbour lists over the active set, in spatial order.
// Gauss–Seidel's colours need each grain's neighbours in the 27 cells
// around the cell it is stored in: the hash is built here unless
// wake_sleepers built it on these very predictions (nothing woke).
void GrainSolver::build_neighbour_lists(const NeighbourReach& nr) {
    if (woke_ || ids_.size() == awake_ids_.size()) {
        hash_.build(p_, std::max(nr.reach, 1e-6f));
        hash_.pack(p_, r_a_);
    }
    woke_ = false;
    sort_active_by_cell();
    neighbour_lists(hash_, p_, r_a_, nr.margin, moves_.data(), nbr_);
}

// Resets the per-slot contact state and decides which movers query the
// host. Within a substep a grain moves at most r by prediction and, per
// iteration, about 2 ω r by its contacts (a Jacobi average never exceeds
// the deepest overlap, under 2 r; a Gauss–Seidel visit resolves overlaps one
// after the other, each pushing the grain only out of its share): beyond
// that reach plus its own radius it cannot touch the host before the next
// substep.
void GrainSolver::prepare_host_queries() {
    const size_t m = ids_.size();
    const float host_reach = 2.0f + 2.0f * s_.relaxation * float(s_.iterations);
    for_grains(m, [&](size_t a) {
        touching_[a] = 0;
        count_[a] = friction_count_[a] = 0;
        delta_[a] = glm::vec3(0.0f);
        host_lambda_[a] = host_spent_[a] = host_roll_spent_[a] = 0;
        host_depth_[a] = -1;
        host_start_[a] = moves_[a] && host_ ? host_->distance(x_a_[a]) : 0.0f;
        near_host_[a] = moves_[a] && host_ && host_start_[a] < host_reach * r_a_[a];
    });
}

// The active slots renumbered in the hash's spatial order (cells in row or
// Morton order, each cell's grains in increasing grain index). Grains that
// fell and mixed are far apart in grain order; in cell order a grain's
// neighbours, and the grains of one colour-schedule run, are close by in
// memory. Each cell keeps its grains' order, so the neighbour lists and the
// sweep visit the same grains in the same order as in grain order: the
// results do not change, bit for bit.
void GrainSolver::sort_active_by_cell() {
    const std::vector<uint32_t> order = hash_.spatial_order();
    auto permute = [&](auto& v) {
        auto old = v;
        for_grains(order.size(), [&](size_t k) { v[k] = old[order[k]]; });
    };
    permute(ids_), permute(x_a_), permute(p_), permute(d_), permute(theta_), permute(r_a_);
    permute(moves_), permute(awake_);
    hash_.renumber(order);
}

}  // namespace snowfx::plugin::grains
