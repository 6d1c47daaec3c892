// The solver's active set (pbd_solver.h, "Sleeping grains cost (almost)
// nothing"): which grains a substep works on, their compact copies,
// predictions and neighbour lists. gather_active runs the steps in order.
#include "grains/pbd_solver.h"

#include "grains/pbd_solver_detail.h"

#include <algorithm>
#include <cmath>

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

// ids_: the awake grains and the sleepers that may matter, in grain order.
// Those sleepers lie within two reaches of an awake grain's prediction (one
// to be woken, one more to be an obstacle of a woken grain): the ones in the
// 27 cells (of side 2 reach) around an awake cell, looked up in the
// sleepers' index (the others cost nothing). When most grains are awake,
// simply all of them.
void GrainSolver::choose_active_ids(float dt, float reach) {
    const size_t n = size(), awake = awake_ids_.size();
    ids_.clear();
    if (awake * 4 >= n) {
        ids_.resize(n);
        for (size_t i = 0; i < n; ++i) ids_[i] = uint32_t(i);
        return;
    }
    if (sleepers_.cell() != 2 * reach) rebuild_sleep_sets(2 * reach);
    mark_cells_near_awake(dt, reach);
    std::vector<uint32_t> near;
    for (uint64_t k : near_awake_) sleepers_.gather(k, near);
    std::sort(near.begin(), near.end());
    ids_.resize(awake + near.size());
    std::merge(awake_ids_.begin(), awake_ids_.end(), near.begin(), near.end(), ids_.begin());
}

// near_awake_: the cells (of side 2 reach) an awake grain's prediction lies
// in, and their 26 neighbours, as sorted unique keys.
void GrainSolver::mark_cells_near_awake(float dt, float reach) {
    const float inv = 1.0f / (2 * reach);
    auto key_at = [&](const glm::vec3& p) { return SleeperIndex::key(glm::ivec3(glm::floor(p * inv))); };
    std::vector<uint64_t> cells;
    cells.reserve(awake_ids_.size());
    for (uint32_t i : awake_ids_) {
        cells.push_back(key_at(x_[i] + capped_step(i, dt)));
        // A grain that may fly free sweeps its full step: the sleepers
        // along all of it take part too (choose_free_flights looks for
        // grains within 1.5 reach of the sweep; samples at most a reach
        // apart put each of them within 2 reach of one).
        const glm::vec3 full = free_step(i, dt);
        const float len = glm::length(full);
        if (len > r_[i] && len <= kMaxFreeStep * reach) {
            const int k = int(std::ceil(len / reach));
            for (int t = 0; t <= k; ++t) {
                const uint64_t key = key_at(x_[i] + full * (float(t) / float(k)));
                if (key != cells.back()) cells.push_back(key);
            }
        }
    }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    near_awake_.clear();
    near_awake_.reserve(cells.size() * 27);
    const uint64_t one_x = uint64_t(1) << 42, one_y = uint64_t(1) << 21;
    for (uint64_t k : cells)
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz)
                    near_awake_.push_back(k + uint64_t(int64_t(dx)) * one_x + uint64_t(int64_t(dy)) * one_y +
                                          uint64_t(int64_t(dz)));
    std::sort(near_awake_.begin(), near_awake_.end());
    near_awake_.erase(std::unique(near_awake_.begin(), near_awake_.end()), near_awake_.end());
}

// The compact per-slot arrays of ids_: movers predicted, sleepers at rest.
void GrainSolver::copy_active(float dt) {
    const size_t m = ids_.size();
    const float keep = std::max(0.0f, 1.0f - s_.damping * dt);
    x_a_.resize(m), p_.resize(m), d_.resize(m), delta_.resize(m), theta_.resize(m), r_a_.resize(m), w_stack_.resize(m);
    count_.resize(m), friction_count_.resize(m), moves_.resize(m), awake_.resize(m), touching_.resize(m);
    host_normal_.resize(m), host_depth_.resize(m), host_lambda_.resize(m), host_spent_.resize(m);
    host_roll_spent_.resize(m);
    near_host_.resize(m), host_start_.resize(m), friction_weight_.resize(m), host_weight_.resize(m);
    for_grains(m, [&](size_t a) {
        const uint32_t i = ids_[a];
        x_a_[a] = x_[i], r_a_[a] = r_[i];
        awake_[a] = moves_[a] = !asleep_[i];
        d_[a] = moves_[a] ? capped_step(i, dt) : glm::vec3(0.0f);
        // Rotation: damped like the velocity (sleepers have none).
        theta_[a] = moves_[a] ? omega_[i] * (keep * dt) : glm::vec3(0.0f);
        p_[a] = x_a_[a] + d_[a];
    });
}

// Wakes a sleeper within an awake grain's reach (the neighbour relation is
// symmetric, so its own list, against the awake grains, decides): it moves
// from rest this substep, with one substep of gravity (the margin covers it).
void GrainSolver::wake_sleepers(float dt, const NeighbourReach& nr) {
    const size_t m = ids_.size();
    hash_.build(p_, std::max(nr.reach, 1e-6f));
    hash_.pack(p_, r_a_);
    std::vector<uint8_t> asleep_near(m);
    for_grains(m, [&](size_t a) { asleep_near[a] = !awake_[a]; });
    neighbour_lists(hash_, p_, r_a_, nr.margin, asleep_near.data(), nbr_);
    for_grains(m, [&](size_t a) {
        if (awake_[a]) return;
        for (uint32_t k = nbr_.offset[a], e = nbr_.offset[a + 1]; k < e; ++k)
            if (awake_[nbr_.list[k]]) {
                moves_[a] = 1;
                d_[a] = capped_step(ids_[a], dt);
                return;
            }
    });
    for_grains(m, [&](size_t a) { p_[a] = x_a_[a] + d_[a]; });
}

// The movers' neighbour lists over the active set, in spatial order.
// Gauss–Seidel's colours need each grain's neighbours in the 27 cells
// around the cell it is stored in: the woken grains' predictions are
// re-hashed first.
void GrainSolver::build_neighbour_lists(const NeighbourReach& nr) {
    const size_t m = ids_.size();
    if (s_.gauss_seidel) {
        bool woken = false;
        for (size_t a = 0; a < m && !woken; ++a) woken = moves_[a] && !awake_[a];
        if (woken) {
            hash_.build(p_, std::max(nr.reach, 1e-6f));
            hash_.pack(p_, r_a_);
        }
    }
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
