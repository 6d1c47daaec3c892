// Jacobi iterations with averaging (Macklin et al. 2014 §4.2): every grain
// gathers its contacts' corrections from the same positions and applies
// their average; see pbd_solver.h. SolverSettings::gauss_seidel = false.
// Its grains do not rotate (SolverSettings::rotation is ignored): friction
// on the centres' relative displacement, and the single-contact rolling
// heuristic (a contact a grain rests on alone has friction min(μ, μr)).
#include "grains/pbd_solver.h"
#include "grains/pbd_solver_detail.h"

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::grains {

using detail::budgeted;
using detail::for_grains;
using detail::kTouch;

void GrainSolver::solve_jacobi() {
    for (int it = 0; it < s_.iterations; ++it) {
        solve_contacts();
        apply_and_collide();
        solve_friction();
    }
}

// Pass 1, gather: grain i sums the non-penetration (and cohesion)
// corrections of its contacts; each slot remembers its penetration
// (-1: not in contact). Fixed sleepers have no lists and zero inverse mass.
void GrainSolver::solve_contacts() {
    const float cohesion = s_.cohesion, range = s_.cohesion_range;
    for_grains(ids_.size(), [&](size_t i) {
        if (!moves_[i]) return;
        const glm::vec3 xi = x_a_[i], moved_i = d_[i];
        const float ri = r_a_[i], wi = w_stack_[i];
        glm::vec3 sum(0.0f);
        uint32_t n = 0;
        for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
            const uint32_t j = nbr_.list[k];
            // Differences of nearby positions plus small displacements: no
            // cancellation however far from the origin the grains are.
            glm::vec3 d = (xi - x_a_[j]) + (moved_i - d_[j]);
            float dist2 = glm::dot(d, d);
            float rest = ri + r_a_[j];
            float reach = cohesion > 0 ? rest * (1 + range) : rest;
            depth_[k] = -1;
            if (dist2 >= reach * reach) continue;
            float dist = std::sqrt(dist2);
            // Coincident centres: separate along a fixed, grain-index-derived axis.
            glm::vec3 nrm = dist > 1e-9f * rest ? d / dist : glm::vec3(0, ids_[i] < ids_[j] ? 1.0f : -1.0f, 0);
            float share = wi / (wi + w_stack_[j]);
            float depth = rest - dist;
            // Resting contacts end an iteration just touching: a 1 % gap
            // still counts as contact for friction.
            if (depth > -kTouch * rest) depth_[k] = std::max(depth, 0.0f);
            if (depth > 0)
                sum += share * depth * nrm;
            else
                sum += share * cohesion * depth * nrm;  // depth < 0: pull back to touching
            ++n;
        }
        delta_[i] = sum;
        count_[i] = n;
    });
}

void GrainSolver::apply_and_collide() {
    const float omega = s_.relaxation;
    for_grains(ids_.size(), [&](size_t i) {
        if (!moves_[i]) return;
        glm::vec3 d = d_[i];
        if (count_[i]) {
            d += delta_[i] * (omega / float(count_[i]));
            touching_[i] = 1;
        }
        d_[i] = collide_host(uint32_t(i), d);
    });
}

// Pass 2, friction (Macklin et al. 2014 §6, eq. 24-25) on the relative
// tangential displacement t over the substep, per contact:
//   static  while spent + |t| <= μs λ: t is cancelled entirely;
//   kinetic otherwise: at most μk λ in total over the substep;
// λ is the normal correction this contact has applied so far in the substep
// (the displacement analogue of the normal impulse).
//
// Combining a grain's requests: its grain contacts' corrections are averaged
// over their count (Jacobi with averaging, Macklin §4.2: piles then stand at
// the Coulomb angle, test_pile.cpp); that average G and the host contact's
// correction H are then combined weighted by their lengths,
// (|G| G + |H| H) / (|G| + |H|). The host thus is not one more contact in
// the average: under a layer of grains sliding together (whose contacts with
// each other ask for nothing) it is applied in full, and where both ask to
// cancel the same motion it is cancelled once (the result is never longer
// than the longer request). Dividing the host's request by the contact
// count, as before, let a one-grain layer on a 30° host slope with μs 0.7
// slide (docs/grains.md, "Layers on slopes"). Each budget is charged with
// what was actually applied at both ends, so whatever is left is corrected
// by the next iteration within the same Coulomb bound. A fixed sleeper takes
// no share.
void GrainSolver::solve_friction() {
    const float omega = s_.relaxation;
    const float mu_s = s_.static_friction, mu_k = s_.kinetic_friction;
    if (mu_s == 0) return;
    const size_t m = ids_.size();
    // (a) λ of every contact from the corrections just applied, and each
    // grain's number of frictional contacts.
    for_grains(m, [&](size_t i) {
        if (!moves_[i]) return;
        const float wi = w_stack_[i];
        uint32_t nf = 0;
        for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
            if (depth_[k] > 0) {
                const uint32_t j = nbr_.list[k];
                const float wj = w_stack_[j], sum = wi + wj;
                const float by_j = moves_[j] ? (wj / sum) / float(count_[j]) : 0.0f;
                // Both ends evaluate the same terms (addition commutes).
                lambda_[k] += depth_[k] * omega * ((wi / sum) / float(count_[i]) + by_j);
            }
            nf += depth_[k] >= 0 && lambda_[k] > 0;
        }
        nf += host_depth_[i] >= 0 && host_lambda_[i] > 0;
        friction_count_[i] = nf;
    });
    const float mu_r = s_.rolling_resistance;
    // Visits grain i's frictional contacts with the displacements after
    // pass 1: f(slot, t / |t|, a, c_i, c_j) for grain contacts (a the
    // budgeted cancellation, c the two ends' requests), host(t / |t|, a).
    auto contacts = [&](size_t i, auto&& f, auto&& host) {
        const uint32_t nf_i = friction_count_[i];
        const glm::vec3 xi = x_a_[i], di = d_[i];
        const float wi = w_stack_[i];
        for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
            if (!(depth_[k] >= 0 && lambda_[k] > 0)) continue;
            const uint32_t j = nbr_.list[k];
            glm::vec3 sep = (xi - x_a_[j]) + (di - d_[j]);
            float dist = glm::length(sep);
            if (!(dist > 0)) continue;
            glm::vec3 nrm = sep / dist;
            glm::vec3 rel = di - d_[j];
            glm::vec3 t = rel - glm::dot(rel, nrm) * nrm;
            float len = glm::length(t);
            if (!(len > 0)) continue;
            const float wj = w_stack_[j], total = wi + wj;
            const uint32_t nf_j = moves_[j] ? friction_count_[j] : 0;
            // Rolling: a grain held by this one contact only (or holding only
            // this grain) could roll over it instead of sliding; rolling is
            // resisted by μr alone. Two or more contacts frustrate rolling.
            const bool rolls = nf_i == 1 || nf_j == 1;
            const float ms = rolls ? std::min(mu_s, mu_r) : mu_s, mk = rolls ? std::min(mu_k, mu_r) : mu_k;
            const float a = budgeted(len, lambda_[k], spent_[k], ms, mk);
            f(k, j, t / len, a, (wi / total) * a, moves_[j] ? (wj / total) * a : 0.0f);
        }
        if (host_depth_[i] >= 0 && host_lambda_[i] > 0) {
            const glm::vec3 nrm = host_normal_[i];
            glm::vec3 t = di - glm::dot(di, nrm) * nrm;
            float len = glm::length(t);
            if (len > 0) host(t / len, budgeted(len, host_lambda_[i], host_spent_[i], mu_s, mu_k));
        }
    };
    // (b) each grain's factors from request to applied correction: grain
    // contacts (friction_weight_) and host (host_weight_).
    for_grains(m, [&](size_t i) {
        friction_weight_[i] = host_weight_[i] = 0;
        if (!moves_[i] || friction_count_[i] == 0) return;
        glm::vec3 g(0.0f);
        uint32_t n = 0;
        float h = 0;
        contacts(
            i, [&](uint32_t, uint32_t, const glm::vec3& dir, float, float ci, float) { g -= ci * dir, ++n; },
            [&](const glm::vec3&, float a) { h = a; });
        if (n == 0 && !(h > 0)) return;
        const float glen = n ? glm::length(g) / float(n) : 0.0f;
        const float both = glen + h;
        if (!(both > 0)) {  // nothing to cancel: the plain average
            friction_weight_[i] = n ? 1.0f / float(n) : 0.0f;
            return;
        }
        friction_weight_[i] = n ? (glen / both) / float(n) : 0.0f;
        host_weight_[i] = h / both;
    });
    // (c) the corrections; budgets charged with both ends' shares.
    for_grains(m, [&](size_t i) {
        delta_[i] = glm::vec3(0.0f);
        const float si = friction_weight_[i], hi = host_weight_[i];
        if (!(si > 0 || hi > 0)) return;
        glm::vec3 sum(0.0f);
        contacts(
            i,
            [&](uint32_t k, uint32_t j, const glm::vec3& dir, float, float ci, float cj) {
                spent_[k] += ci * si + cj * friction_weight_[j];
                sum -= (ci * si) * dir;
            },
            [&](const glm::vec3& dir, float a) {
                host_spent_[i] += a * hi;
                sum -= (a * hi) * dir;
            });
        delta_[i] = sum;
    });
    for_grains(m, [&](size_t i) {
        if (moves_[i] && friction_count_[i]) d_[i] += delta_[i];
    });
}

}  // namespace snowfx::plugin::grains
