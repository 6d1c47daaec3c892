// Gauss–Seidel iterations per colour (SolverSettings::gauss_seidel, the
// default; see pbd_solver.h and colour_schedule.h).
//
// Per iteration, the colours in a fixed order; within a colour, its cells in
// parallel, the grains of a cell one after the other. Visiting grain i:
//   - it first takes the reactions its partners left for it (below);
//   - per contact, in its list's order, against its neighbours' current
//     positions: the full correction of the pair (non-penetration, or the
//     cohesion pull), of which i moves its share w_i / (w_i + w_j) at once
//     (the next contact sees it) and leaves the partner's share, opposite,
//     in the partner's slot of the contact (reaction_); then the host (in
//     full); then friction the same way, per contact.
// Nothing is averaged over a grain's contact count, so a grain in the bulk
// of a layer gets the full friction of each contact (the Jacobi average
// divides it by the count: a seeded layer 10 r thick with μs 0.7 flowed down
// 30°, bench_plugin_grains_slope), and the weight of the grains above
// reaches the ones below within the substep.
//
// Why the reactions: if each grain moved only its own share of what it
// finds, its partner, visited later, would find less left to correct, and a
// pair's corrections would not be equal and opposite. That bias follows the
// sweep order everywhere at once: a slightly overlapping block in free space
// gained a net momentum of 0.1 m/s a grain, and a cohesive wall slid across
// the ground at 2 m/s. With the reactions every pair correction moves both
// grains, mass-weighted: momentum is conserved as in the Jacobi solver.
//
// Per contact (slots k of i's list and k' of j's for the same pair,
// mirror_): λ and the friction budget are the two ends' sums, λ_k + λ_k' and
// spent_k + spent_k'. Grain i writes its own grain and slots and, for the
// reactions, j's slot k'; it reads j's position and slot. j is in i's cell
// (the same sequential task) or in a cell of another colour (not visited
// meanwhile), so no two tasks touch the same data and the result does not
// depend on the thread count.
#include "grains/pbd_solver.h"
#include "grains/pbd_solver_detail.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::grains {

using detail::budgeted;
using detail::for_grains;
using detail::kTouch;

namespace {
constexpr uint32_t kNoMirror = ~0u;
}

// Each slot's partner slot (kNoMirror for a fixed sleeper, which has no
// list). The lists are symmetric: both ends were searched from the same
// positions with the same reach.
void GrainSolver::find_mirrors() {
    mirror_.resize(nbr_.list.size());
    for_grains(ids_.size(), [&](size_t i) {
        for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
            const uint32_t j = nbr_.list[k];
            mirror_[k] = kNoMirror;
            if (!moves_[j]) continue;
            for (uint32_t q = nbr_.offset[j], qe = nbr_.offset[j + 1]; q < qe; ++q)
                if (nbr_.list[q] == i) {
                    mirror_[k] = q;
                    break;
                }
        }
    });
}

// The reactions grain i's partners have left in its slots since it last
// took them. A partner j writes i's slot for the pair (its only writer)
// while i is not being visited: j is in i's cell (the same sequential task)
// or in a cell of another colour. So i reads its own slots in a row instead
// of gathering from its partners' lists.
glm::vec3 GrainSolver::take_reactions(uint32_t i) {
    glm::vec3 sum(0.0f);
    for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
        sum += reaction_[k];
        reaction_[k] = glm::vec3(0.0f);
    }
    return sum;
}

void GrainSolver::relax_grain(uint32_t i, float cohesion) {
    const float omega = s_.relaxation, range = s_.cohesion_range;
    const glm::vec3 xi = x_a_[i];
    glm::vec3 di = d_[i] + take_reactions(i);
    const float ri = r_a_[i], wi = w_stack_[i];
    const uint32_t begin = nbr_.offset[i], end = nbr_.offset[i + 1];
    auto lambda = [&](uint32_t k) { return lambda_[k] + (mirror_[k] != kNoMirror ? lambda_[mirror_[k]] : 0.0f); };
    auto share = [&](uint32_t j) { return wi / (wi + w_stack_[j]); };

    // Non-penetration and cohesion.
    uint32_t n = 0;
    for (uint32_t k = begin; k < end; ++k) {
        const uint32_t j = nbr_.list[k];
        // Differences of nearby positions plus small displacements: no
        // cancellation however far from the origin the grains are.
        const glm::vec3 sep = (xi - x_a_[j]) + (di - d_[j]);
        const float dist2 = glm::dot(sep, sep);
        const float rest = ri + r_a_[j];
        const float reach = cohesion > 0 ? rest * (1 + range) : rest;
        depth_[k] = -1;
        if (dist2 >= reach * reach) continue;
        ++n;
        const float dist = std::sqrt(dist2);
        // Coincident centres: separate along a fixed, index-derived axis.
        const glm::vec3 nrm = dist > 1e-9f * rest ? sep / dist : glm::vec3(0, i < j ? 1.0f : -1.0f, 0);
        const float depth = rest - dist;
        // Resting contacts end an iteration just touching: a 1 % gap still
        // counts as contact for friction.
        if (depth > -kTouch * rest) depth_[k] = std::max(depth, 0.0f);
        // The pair's correction along nrm: apart by the overlap, or back
        // towards touching by cohesion's share of the gap.
        const float c = depth > 0 ? omega * depth : omega * cohesion * depth;
        const float si = share(j);
        di += (si * c) * nrm;
        if (mirror_[k] != kNoMirror) reaction_[mirror_[k]] -= ((1 - si) * c) * nrm;
        if (depth > 0) lambda_[k] += c;
    }
    count_[i] = n;
    if (n) touching_[i] = 1;

    di = collide_host(i, di);

    // Friction (Macklin §6) on the relative tangential displacement over
    // the substep; rolling resistance as in the Jacobi solver (a contact one
    // of its grains rests on alone has friction min(μ, μr)).
    const float mu_s = s_.static_friction, mu_k = s_.kinetic_friction, mu_r = s_.rolling_resistance;
    uint32_t nf = 0;
    for (uint32_t k = begin; k < end; ++k) nf += depth_[k] >= 0 && lambda(k) > 0;
    nf += host_depth_[i] >= 0 && host_lambda_[i] > 0;
    friction_count_[i] = nf;
    if (mu_s > 0 && nf > 0) {
        for (uint32_t k = begin; k < end; ++k) {
            if (!(depth_[k] >= 0)) continue;
            const float lam = lambda(k);
            if (!(lam > 0)) continue;
            const uint32_t j = nbr_.list[k];
            const glm::vec3 sep = (xi - x_a_[j]) + (di - d_[j]);
            const float dist = glm::length(sep);
            if (!(dist > 0)) continue;
            const glm::vec3 nrm = sep / dist;
            const glm::vec3 rel = di - d_[j];
            const glm::vec3 t = rel - glm::dot(rel, nrm) * nrm;
            const float len = glm::length(t);
            if (!(len > 0)) continue;
            const uint32_t nf_j = moves_[j] ? friction_count_[j] : 0;
            const bool rolls = nf == 1 || nf_j == 1;
            const float ms = rolls ? std::min(mu_s, mu_r) : mu_s, mk = rolls ? std::min(mu_k, mu_r) : mu_k;
            const float spent = spent_[k] + (mirror_[k] != kNoMirror ? spent_[mirror_[k]] : 0.0f);
            const float c = budgeted(len, lam, spent, ms, mk);
            const float si = share(j);
            di -= (si * c / len) * t;
            if (mirror_[k] != kNoMirror) reaction_[mirror_[k]] += ((1 - si) * c / len) * t;
            spent_[k] += c;
        }
        if (host_depth_[i] >= 0 && host_lambda_[i] > 0) {
            const glm::vec3 nrm = host_normal_[i];
            const glm::vec3 t = di - glm::dot(di, nrm) * nrm;
            const float len = glm::length(t);
            if (len > 0) {
                const float c = budgeted(len, host_lambda_[i], host_spent_[i], mu_s, mu_k);
                di -= (c / len) * t;
                host_spent_[i] += c;
            }
        }
    }
    d_[i] = di;
}

void GrainSolver::solve_gauss_seidel() {
    find_mirrors();
    build_colour_schedule(hash_, p_, moves_.data(), schedule_);
    reaction_.assign(nbr_.list.size(), glm::vec3(0.0f));
    // Müller et al. 2007 §3.3: n iterations of stiffness k' act as
    // 1 - (1 - k')^n; k' = 1 - (1 - k)^(1/n) pulls as hard as k once,
    // whatever the iteration count.
    const float cohesion = 1 - std::pow(1 - s_.cohesion, 1.0f / float(s_.iterations));
    const ColourSchedule& cs = schedule_;
    for (int it = 0; it < s_.iterations; ++it)
        for (int c = 0; c < 8; ++c)
            tbb::parallel_for(tbb::blocked_range<uint32_t>(cs.colour_runs[c], cs.colour_runs[c + 1], 64),
                              [&](const tbb::blocked_range<uint32_t>& r) {
                                  for (uint32_t run = r.begin(); run < r.end(); ++run)
                                      for (uint32_t g = cs.run_start[run]; g < cs.run_start[run + 1]; ++g)
                                          relax_grain(cs.grains[g], cohesion);
                              });
    // The reactions left since each grain's last visit (each grain reads and
    // clears only its own slots: any order), then the host once more, so that no reaction leaves
    // a grain inside it.
    for_grains(ids_.size(), [&](size_t i) {
        if (!moves_[i]) return;
        glm::vec3 di = d_[i] + take_reactions(uint32_t(i));
        if (near_host_[i]) {
            glm::vec3 nrm;
            const float depth = r_a_[i] - host_->distance_and_normal(x_a_[i] + di, nrm);
            if (depth > 0) di += depth * nrm;
        }
        d_[i] = di;
    });
}

}  // namespace snowfx::grains
