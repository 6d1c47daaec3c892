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
//     full); then friction the same way, per contact: on the centres'
//     displacements (friction_without_rotation, the default) or, with
//     SolverSettings::rotation, at the contact points with the grains'
//     rotations, plus rolling resistance (contact_impulse below; the
//     partner's share of the turn goes to reaction_turn_).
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
// mirror_): λ and the friction (and rolling) budgets are the two ends'
// sums, λ_k + λ_k' and spent_k + spent_k'. Grain i writes its own grain and slots and, for the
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

namespace snowfx::plugin::grains {

using detail::budgeted;
using detail::for_grains;
using detail::kTouch;

namespace {
constexpr uint32_t kNoMirror = ~0u;
// Solid spheres, I = 2/5 m r²: a tangential impulse p at the surface turns a
// grain by r p / I = kSpin w p / r, and moves its contact point by
// kContactMass w p (w p linearly, kSpin w p by the turn).
constexpr float kSpin = 2.5f;
constexpr float kContactMass = 1.0f + kSpin;
}  // namespace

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
// Without rotation there are no turn reactions (reaction_turn_ is empty):
// the default model keeps its memory traffic.
glm::vec3 GrainSolver::take_reactions(uint32_t i, glm::vec3& turn) {
    glm::vec3 sum(0.0f);
    const uint32_t begin = nbr_.offset[i], end = nbr_.offset[i + 1];
    for (uint32_t k = begin; k < end; ++k) {
        sum += reaction_[k];
        reaction_[k] = glm::vec3(0.0f);
    }
    if (s_.rotation)
        for (uint32_t k = begin; k < end; ++k) {
            turn += reaction_turn_[k];
            reaction_turn_[k] = glm::vec3(0.0f);
        }
    return sum;
}

void GrainSolver::relax_grain(uint32_t i, float cohesion) {
    const float omega = s_.relaxation, range = s_.cohesion_range;
    const glm::vec3 xi = x_a_[i];
    glm::vec3 ti = theta_[i];
    glm::vec3 di = d_[i] + take_reactions(i, ti);
    const float ri = r_a_[i], wi = w_stack_[i];
    const uint32_t begin = nbr_.offset[i], end = nbr_.offset[i + 1];
    auto share = [&](uint32_t j) { return wi / (wi + w_stack_[j]); };

    // Non-penetration and cohesion (through the centres: no torque).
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
        // Coincident centres: separate along a fixed, grain-index-derived axis.
        const glm::vec3 nrm = dist > 1e-9f * rest ? sep / dist : glm::vec3(0, ids_[i] < ids_[j] ? 1.0f : -1.0f, 0);
        const float depth = rest - dist;
        // Resting contacts end an iteration just touching: a 1 % gap still
        // counts as contact for friction.
        if (depth > -kTouch * rest) depth_[k] = std::max(depth, 0.0f);
        // The pair's correction along nrm: apart by the overlap, or back
        // towards touching by cohesion's share of the gap.
        // The failing layer's bonds are broken (slide_cohesion false).
        const float coh = !s_.slide_cohesion && (steep_[i] || steep_[j]) ? 0.0f : cohesion;
        const float c = depth > 0 ? omega * depth : omega * coh * depth;
        const float si = share(j);
        di += (si * c) * nrm;
        if (mirror_[k] != kNoMirror) reaction_[mirror_[k]] -= ((1 - si) * c) * nrm;
        if (depth > 0) lambda_[k] += c;
    }
    count_[i] = n;
    if (n) touching_[i] = 1;

    di = collide_host(i, di);
    if (s_.rotation) {
        grain_friction(i, di, ti);
        host_friction(i, di, ti);
    } else {
        friction_without_rotation(i, di);
    }
    d_[i] = di;
    theta_[i] = ti;
}

// Slot k of grain i (displaced by di) as a frictional contact: touching,
// with a normal correction over the substep (λ of both ends, > 0); its λ
// and the normal from the partner towards i.
bool GrainSolver::frictional_contact(uint32_t i, uint32_t k, const glm::vec3& di, float& lam, glm::vec3& nrm) const {
    if (!(depth_[k] >= 0)) return false;
    const uint32_t m = mirror_[k];
    lam = lambda_[k] + (m != kNoMirror ? lambda_[m] : 0.0f);
    if (!(lam > 0)) return false;
    const uint32_t j = nbr_.list[k];
    const glm::vec3 sep = (x_a_[i] - x_a_[j]) + (di - d_[j]);
    const float dist = glm::length(sep);
    if (!(dist > 0)) return false;
    nrm = sep / dist;
    return true;
}

namespace {

// A contact's two grains (j may be the host: w = 0) and what friction and
// rolling resistance do to them: the tangential impulse `force` on i at its
// contact point (-force on j) and the torque impulse `torque` on i (-torque
// on j), from the contact points' slip and the grains' relative rotation
// `roll` about tangent axes, both in the tangent plane. `spent` and `rolled`
// are the budgets this call uses (impulse; torque over r_eff).
struct ContactImpulse {
    glm::vec3 force{0.0f}, torque{0.0f};
    float spent = 0, rolled = 0;
};

// A contact as friction sees it: its normal, the contact points' slip and
// the relative rotation (tangential), the grains' inverse masses and radii
// (the host: wj = 0, rj = ri), the substep's normal impulse and the budgets
// the pair has used this substep.
struct FrictionContact {
    glm::vec3 nrm, slip, roll;
    float wi, wj, ri, rj;
    float normal, spent, rolled;
};

// The material's coefficients: static and kinetic friction, rolling resistance.
struct FrictionCoefficients {
    float mu_s, mu_k, mu_r;
};

ContactImpulse contact_impulse(const FrictionContact& c, const FrictionCoefficients& m) {
    using detail::budgeted;
    const glm::vec3 &nrm = c.nrm, &slip = c.slip, &roll = c.roll;
    const float wi = c.wi, wj = c.wj, ri = c.ri, rj = c.rj, normal = c.normal, spent = c.spent, rolled = c.rolled;
    const float mu_s = m.mu_s, mu_k = m.mu_k, mu_r = m.mu_r;
    ContactImpulse out;
    const float w = wi + wj, r_eff = wj > 0 ? ri * rj / (ri + rj) : ri;
    // Angular inverse masses, and the coupling of a tangential impulse u
    // into the relative rotation (α n × u; zero for equal grains).
    const float a = kSpin * wi / (ri * ri) + kSpin * wj / (rj * rj);
    const float alpha = kSpin * (wi / ri - (wj > 0 ? wj / rj : 0.0f));
    // Sticking and not rolling: the impulse pair that cancels slip and roll
    // together. From  kContactMass w u + α n × T = slip,  A T - α n × u = roll.
    if (mu_r > 0) {
        const glm::vec3 u = (slip - (alpha / a) * glm::cross(nrm, roll)) / (kContactMass * w - alpha * alpha / a);
        const glm::vec3 t = (roll + alpha * glm::cross(nrm, u)) / a;
        const float lu = glm::length(u), lt = glm::length(t) / r_eff;
        if (spent + lu <= mu_s * normal && rolled + lt <= mu_r * normal) return {u, t, lu, lt};
    }
    // Otherwise sliding (kinetic once beyond the static cone), then the
    // rolling it leaves, each within its budget.
    const float len = glm::length(slip);
    if (len > 0) {
        const float p = budgeted(len / (kContactMass * w), normal, spent, mu_s, mu_k);
        out.force = (p / len) * slip;
        out.spent = p;
    }
    const glm::vec3 left = roll + alpha * glm::cross(nrm, out.force);
    const float angle = glm::length(left);
    if (angle > 0 && mu_r > 0) {
        const float p = budgeted(angle / (a * r_eff), normal, rolled, mu_r, mu_r);
        out.torque = (p * r_eff / angle) * left;
        out.rolled = p;
    }
    return out;
}

glm::vec3 tangential(const glm::vec3& v, const glm::vec3& n) { return v - glm::dot(v, n) * n; }

}  // namespace

// Friction and rolling resistance of grain i's grain contacts, on the
// displacement di and rotation ti of its substep (see the top of this file).
void GrainSolver::grain_friction(uint32_t i, glm::vec3& di, glm::vec3& ti) {
    const float mu_s = s_.static_friction, mu_k = s_.kinetic_friction, mu_r = s_.rolling_resistance;
    if (!(mu_s > 0) || steep_[i]) return;  // no friction: no torque either
    const float ri = r_a_[i], wi = w_a_[i];
    for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
        float lam;
        glm::vec3 nrm;
        if (steep_[nbr_.list[k]] || !frictional_contact(i, k, di, lam, nrm)) continue;
        const uint32_t m = mirror_[k], j = nbr_.list[k];
        const float rj = r_a_[j], wj = w_a_[j];
        // Slip: the relative displacement of the contact points, i's at
        // -ri n, j's at +rj n. Roll: the relative rotation about tangent
        // axes. The normal impulse of the substep: λ is the pair's relative
        // correction, the impulse times the summed inverse mass.
        const glm::vec3 slip = tangential((di - d_[j]) - glm::cross(ri * ti + rj * theta_[j], nrm), nrm);
        const glm::vec3 roll = tangential(ti - theta_[j], nrm);
        const FrictionContact contact{nrm, slip, roll, wi, wj, ri, rj, lam / (wi + wj),
                                      spent_[k] + (m != kNoMirror ? spent_[m] : 0.0f),
                                      roll_spent_[k] + (m != kNoMirror ? roll_spent_[m] : 0.0f)};
        const ContactImpulse c = contact_impulse(contact, {mu_s, mu_k, mu_r});
        const glm::vec3 spin = glm::cross(nrm, c.force);
        di -= wi * c.force;
        ti += (kSpin * wi / ri) * spin - (kSpin * wi / (ri * ri)) * c.torque;
        if (m != kNoMirror) {
            reaction_[m] += wj * c.force;
            reaction_turn_[m] += (kSpin * wj / rj) * spin + (kSpin * wj / (rj * rj)) * c.torque;
        }
        spent_[k] += c.spent;
        roll_spent_[k] += c.rolled;
    }
}

// The same against the host (static: i takes every correction).
void GrainSolver::host_friction(uint32_t i, glm::vec3& di, glm::vec3& ti) {
    const float mu_s = s_.static_friction, mu_k = s_.kinetic_friction, mu_r = s_.rolling_resistance;
    if (!(mu_s > 0) || steep_[i] || !(host_depth_[i] >= 0) || !(host_lambda_[i] > 0)) return;
    const glm::vec3 nrm = host_normal_[i];
    const float ri = r_a_[i], wi = w_a_[i];
    const glm::vec3 slip = tangential(di - glm::cross(ri * ti, nrm), nrm);
    const glm::vec3 roll = tangential(ti, nrm);
    const FrictionContact contact{nrm, slip, roll, wi, 0.0f, ri, ri, host_lambda_[i] / wi,
                                  host_spent_[i], host_roll_spent_[i]};
    const ContactImpulse c = contact_impulse(contact, {mu_s, mu_k, mu_r});
    di -= wi * c.force;
    ti += (kSpin * wi / ri) * glm::cross(nrm, c.force) - (kSpin * wi / (ri * ri)) * c.torque;
    host_spent_[i] += c.spent;
    host_roll_spent_[i] += c.rolled;
}

// Grains that do not rotate (SolverSettings::rotation = false): friction on
// the relative displacement of the centres; rolling resistance as in the
// Jacobi solver (a contact one of its grains rests on alone has friction
// min(μ, μr)).
void GrainSolver::friction_without_rotation(uint32_t i, glm::vec3& di) {
    const float mu_s = s_.static_friction, mu_k = s_.kinetic_friction, mu_r = s_.rolling_resistance;
    const float wi = w_stack_[i];
    const uint32_t begin = nbr_.offset[i], end = nbr_.offset[i + 1];
    auto lambda = [&](uint32_t k) { return lambda_[k] + (mirror_[k] != kNoMirror ? lambda_[mirror_[k]] : 0.0f); };
    uint32_t nf = 0;
    for (uint32_t k = begin; k < end; ++k) nf += depth_[k] >= 0 && lambda(k) > 0;
    nf += host_depth_[i] >= 0 && host_lambda_[i] > 0;
    friction_count_[i] = nf;
    if (nf == 0) return;
    // A contact of a sliding surface grain (the slope limit, pbd_slope_limit.cpp)
    // has kinetic friction only: the failing layer slides with μ = slide_friction.
    const float mu_slide = std::min(s_.slide_friction, mu_s);
    for (uint32_t k = begin; k < end; ++k) {
        float lam;
        glm::vec3 nrm;
        const bool slides = steep_[i] || steep_[nbr_.list[k]];
        if (!((slides ? mu_slide : mu_s) > 0) || !frictional_contact(i, k, di, lam, nrm)) continue;
        const uint32_t j = nbr_.list[k];
        const glm::vec3 t = tangential(di - d_[j], nrm);
        const float len = glm::length(t);
        if (!(len > 0)) continue;
        const uint32_t nf_j = moves_[j] ? friction_count_[j] : 0;
        const bool rolls = nf == 1 || nf_j == 1;
        float ms = rolls ? std::min(mu_s, mu_r) : mu_s, mk = rolls ? std::min(mu_k, mu_r) : mu_k;
        if (slides) ms = mk = std::min(mk, mu_slide);
        const float spent = spent_[k] + (mirror_[k] != kNoMirror ? spent_[mirror_[k]] : 0.0f);
        const float c = budgeted(len, lam, spent, ms, mk);
        const float si = wi / (wi + w_stack_[j]);
        di -= (si * c / len) * t;
        if (mirror_[k] != kNoMirror) reaction_[mirror_[k]] += ((1 - si) * c / len) * t;
        spent_[k] += c;
    }
    if (host_depth_[i] >= 0 && host_lambda_[i] > 0 && mu_s > 0) {
        const glm::vec3 t = tangential(di, host_normal_[i]);
        const float len = glm::length(t);
        if (len > 0) {
            const float ms = steep_[i] ? std::min(mu_k, mu_slide) : mu_s, mk = steep_[i] ? ms : mu_k;
            const float c = budgeted(len, host_lambda_[i], host_spent_[i], ms, mk);
            di -= (c / len) * t;
            host_spent_[i] += c;
        }
    }
}

void GrainSolver::solve_gauss_seidel() {
    find_mirrors();
    build_colour_schedule(hash_, p_, moves_.data(), schedule_);
    reaction_.assign(nbr_.list.size(), glm::vec3(0.0f));
    if (s_.rotation)
        reaction_turn_.assign(nbr_.list.size(), glm::vec3(0.0f));
    else
        reaction_turn_.clear();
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
        glm::vec3 turn(0.0f);
        glm::vec3 di = d_[i] + take_reactions(uint32_t(i), turn);
        theta_[i] += turn;
        if (near_host_[i] && !host_out_of_reach(uint32_t(i), di)) {
            glm::vec3 nrm;
            const float depth = r_a_[i] - host_->distance_and_normal(x_a_[i] + di, nrm);
            if (depth > 0) di += depth * nrm;
        }
        d_[i] = di;
    });
}

}  // namespace snowfx::plugin::grains
