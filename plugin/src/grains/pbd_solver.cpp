// The PBD grain solver (see pbd_solver.h for the algorithm and references).
#include "grains/pbd_solver.h"

#include "abi/generator.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace snowfx::grains {
namespace {

using plugin::InvalidArgument;

std::string str(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

void require(bool ok, const char* name, const char* expected, double got) {
    if (!ok) throw InvalidArgument(std::string(name) + ": expected " + expected + ", got " + str(got));
}

template <class F>
void for_grains(size_t n, F&& f) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 2048), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) f(i);
    });
}

// Gap (fraction of the contact distance) within which a contact still
// counts as touching for friction.
constexpr float kTouch = 0.01f;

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
    require(finite(s.rolling_resistance) && s.rolling_resistance >= 0, "rolling_resistance", "a finite number >= 0",
            s.rolling_resistance);
    require(finite(s.stacking) && s.stacking >= 0, "stacking", "a finite number >= 0", s.stacking);
    require(finite(s.relaxation) && s.relaxation > 0 && s.relaxation < 2, "relaxation", "a number in (0, 2)",
            s.relaxation);
}

GrainSolver::GrainSolver(const SolverSettings& settings, std::shared_ptr<const HostSdf> host)
    : s_(settings), host_(std::move(host)) {
    validate(s_);
}

void GrainSolver::reserve(size_t n) {
    x_.reserve(n), v_.reserve(n), r_.reserve(n), w_.reserve(n);
}

void GrainSolver::add_grain(const glm::vec3& position, float radius, const glm::vec3& velocity) {
    require(std::isfinite(radius) && radius > 0, "radius", "a finite number > 0 (m)", radius);
    require(std::isfinite(position.x) && std::isfinite(position.y) && std::isfinite(position.z), "position",
            "finite coordinates", double(position.x + position.y + position.z));
    x_.push_back(position);
    v_.push_back(velocity);
    r_.push_back(radius);
    w_.push_back(1.0f / (radius * radius * radius));  // one density: mass ∝ r³
}

void GrainSolver::predict(float dt) {
    const size_t n = size();
    // Per-substep scratch (grains may have been added or removed).
    p_.resize(n), d_.resize(n), delta_.resize(n), w_stack_.resize(n), count_.resize(n), friction_count_.resize(n);
    touching_.resize(n), host_normal_.resize(n), host_depth_.resize(n), host_lambda_.resize(n), host_spent_.resize(n);
    near_host_.resize(n);
    const float keep = std::max(0.0f, 1.0f - s_.damping * dt);
    const float reach = 2.0f + 2.0f * s_.relaxation * float(s_.iterations);
    for_grains(n, [&](size_t i) {
        glm::vec3 v = (v_[i] + s_.gravity * dt) * keep;
        glm::vec3 step = v * dt;
        float len = glm::length(step);
        if (len > r_[i]) step *= r_[i] / len;  // tunnelling guard
        d_[i] = step;
        p_[i] = x_[i] + step;
        touching_[i] = 0;
        host_lambda_[i] = host_spent_[i] = 0;
        // Within a substep a grain moves at most r by prediction and at most
        // 2 ω r per iteration by its contacts (an averaged correction never
        // exceeds the deepest overlap, under 2 r): beyond that reach plus its
        // own radius it cannot touch the host before the next substep.
        near_host_[i] = host_ && host_->distance(x_[i]) < reach * r_[i];
    });
}

// Pass 1, gather: grain i sums the non-penetration (and cohesion)
// corrections of its contacts; each slot remembers its penetration
// (-1: not in contact).
void GrainSolver::solve_contacts() {
    const float cohesion = s_.cohesion, range = s_.cohesion_range;
    for_grains(size(), [&](size_t i) {
        const glm::vec3 xi = x_[i], moved_i = d_[i];
        const float ri = r_[i], wi = w_stack_[i];
        glm::vec3 sum(0.0f);
        uint32_t n = 0;
        for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
            const uint32_t j = nbr_.list[k];
            // Differences of nearby positions plus small displacements: no
            // cancellation however far from the origin the grains are.
            glm::vec3 d = (xi - x_[j]) + (moved_i - d_[j]);
            float dist2 = glm::dot(d, d);
            float rest = ri + r_[j];
            float reach = cohesion > 0 ? rest * (1 + range) : rest;
            depth_[k] = -1;
            if (dist2 >= reach * reach) continue;
            float dist = std::sqrt(dist2);
            // Coincident centres: separate along a fixed, index-derived axis.
            glm::vec3 nrm = dist > 1e-9f * rest ? d / dist : glm::vec3(0, i < j ? 1.0f : -1.0f, 0);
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
    for_grains(size(), [&](size_t i) {
        glm::vec3 d = d_[i];
        if (count_[i]) {
            d += delta_[i] * (omega / float(count_[i]));
            touching_[i] = 1;
        }
        host_depth_[i] = -1;
        if (near_host_[i]) {
            glm::vec3 nrm;
            float depth = r_[i] - host_->distance_and_normal(x_[i] + d, nrm);
            if (depth > -kTouch * r_[i]) {
                if (depth > 0) {
                    d += depth * nrm;
                    host_lambda_[i] += depth;  // the host takes no share: applied in full
                }
                host_depth_[i] = std::max(depth, 0.0f);
                host_normal_[i] = nrm;
                touching_[i] = 1;
            }
        }
        d_[i] = d;
    });
}

// Pass 2, friction (Macklin et al. 2014 §6, eq. 24-25) on the relative
// tangential displacement t over the substep, per contact:
//   static  while spent + |t| <= μs λ: t is cancelled entirely;
//   kinetic otherwise: at most μk λ in total over the substep;
// λ is the normal correction this contact has applied so far in the substep
// (the displacement analogue of the normal impulse). The Jacobi averaging
// divides each contact's correction by the grain's frictional contact count;
// the budget is charged with what was actually applied, so whatever the
// averaging leaves is corrected by the next iteration within the same
// Coulomb bound instead of being lost.
void GrainSolver::solve_friction() {
    const float omega = s_.relaxation;
    const float mu_s = s_.static_friction, mu_k = s_.kinetic_friction;
    if (mu_s == 0) return;
    // (a) λ of every contact from the corrections just applied, and each
    // grain's number of frictional contacts.
    for_grains(size(), [&](size_t i) {
        const float wi = w_stack_[i];
        uint32_t nf = 0;
        for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
            if (depth_[k] > 0) {
                const uint32_t j = nbr_.list[k];
                const float wj = w_stack_[j], sum = wi + wj;
                // Both ends evaluate the same terms (addition commutes).
                lambda_[k] += depth_[k] * omega * ((wi / sum) / float(count_[i]) + (wj / sum) / float(count_[j]));
            }
            nf += depth_[k] >= 0 && lambda_[k] > 0;
        }
        nf += host_depth_[i] >= 0 && host_lambda_[i] > 0;
        friction_count_[i] = nf;
    });
    // (b) corrections, gathered from the displacements after pass 1.
    const float mu_r = s_.rolling_resistance;
    auto budgeted = [](float len, float lambda, float spent, float ms, float mk) {
        if (spent + len <= ms * lambda) return len;
        return std::clamp(mk * lambda - spent, 0.0f, len);
    };
    for_grains(size(), [&](size_t i) {
        const uint32_t nf_i = friction_count_[i];
        if (nf_i == 0) return;
        const glm::vec3 xi = x_[i], di = d_[i];
        const float wi = w_stack_[i];
        glm::vec3 sum(0.0f);
        for (uint32_t k = nbr_.offset[i], e = nbr_.offset[i + 1]; k < e; ++k) {
            if (!(depth_[k] >= 0 && lambda_[k] > 0)) continue;
            const uint32_t j = nbr_.list[k];
            glm::vec3 sep = (xi - x_[j]) + (di - d_[j]);
            float dist = glm::length(sep);
            if (!(dist > 0)) continue;
            glm::vec3 nrm = sep / dist;
            glm::vec3 rel = di - d_[j];
            glm::vec3 t = rel - glm::dot(rel, nrm) * nrm;
            float len = glm::length(t);
            if (!(len > 0)) continue;
            const float wj = w_stack_[j], total = wi + wj;
            const float share_i = (wi / total) / float(nf_i), share_j = (wj / total) / float(friction_count_[j]);
            // Rolling: a grain held by this one contact only (or holding only
            // this grain) could roll over it instead of sliding; rolling is
            // resisted by μr alone. Two or more contacts frustrate rolling.
            const bool rolls = nf_i == 1 || friction_count_[j] == 1;
            const float ms = rolls ? std::min(mu_s, mu_r) : mu_s, mk = rolls ? std::min(mu_k, mu_r) : mu_k;
            const float a = budgeted(len, lambda_[k], spent_[k], ms, mk);
            spent_[k] += a * (share_i + share_j);
            sum -= (share_i * a / len) * t;
        }
        if (host_depth_[i] >= 0 && host_lambda_[i] > 0) {
            const glm::vec3 nrm = host_normal_[i];
            glm::vec3 t = di - glm::dot(di, nrm) * nrm;
            float len = glm::length(t);
            if (len > 0) {
                const float share = 1.0f / float(nf_i);
                const float a = budgeted(len, host_lambda_[i], host_spent_[i], mu_s, mu_k);
                host_spent_[i] += a * share;
                sum -= (share * a / len) * t;
            }
        }
        delta_[i] = sum;
    });
    for_grains(size(), [&](size_t i) {
        if (friction_count_[i]) d_[i] += delta_[i];
    });
}

SubstepStats GrainSolver::finish(float dt) {
    const float sleep2 = s_.sleep_velocity * s_.sleep_velocity;
    const float inv_dt = 1.0f / dt;
    for_grains(size(), [&](size_t i) {
        glm::vec3 v = d_[i] * inv_dt;
        if (touching_[i] && glm::dot(v, v) < sleep2) {
            v_[i] = glm::vec3(0.0f);
            touching_[i] = 2;  // asleep: keeps x
            return;
        }
        v_[i] = v;
        x_[i] += d_[i];
    });
    SubstepStats st;
    for (size_t i = 0; i < size(); ++i) {
        st.sleeping += touching_[i] == 2;
        st.contacts += count_[i];
        st.max_speed = std::max(st.max_speed, glm::length(v_[i]));
    }
    return st;
}

void GrainSolver::scale_masses(float r_max) {
    if (s_.stacking == 0 || glm::length(s_.gravity) == 0) {
        w_stack_ = w_;
        return;
    }
    const glm::vec3 up = -glm::normalize(s_.gravity);
    float low = std::numeric_limits<float>::max();
    for (auto& p : p_) low = std::min(low, glm::dot(p, up));
    const float k = s_.stacking / r_max;
    for_grains(size(), [&](size_t i) {
        // Inverse mass grows with height; capped so floats stay finite.
        w_stack_[i] = w_[i] * std::exp(std::min(k * (glm::dot(p_[i], up) - low), 60.0f));
    });
}

SubstepStats GrainSolver::substep(float dt) {
    require(std::isfinite(dt) && dt > 0, "dt", "a finite time step > 0 (s)", dt);
    if (size() == 0) return {};
    predict(dt);
    float r_max = *std::max_element(r_.begin(), r_.end());
    // Neighbours once per substep (Macklin §4): the margin covers cohesion's
    // reach and the corrections made during the iterations.
    float margin = 2 * r_max * s_.cohesion_range * (s_.cohesion > 0) + 0.5f * r_max;
    find_neighbours(p_, r_, margin, hash_, nbr_);
    const size_t slots = nbr_.list.size();
    depth_.resize(slots);
    lambda_.assign(slots, 0.0f);
    spent_.assign(slots, 0.0f);
    scale_masses(r_max);
    for (int it = 0; it < s_.iterations; ++it) {
        solve_contacts();
        apply_and_collide();
        solve_friction();
    }
    return finish(dt);
}

float GrainSolver::relax_overlaps(int passes, int iterations) {
    const SolverSettings keep = s_;
    s_.gravity = glm::vec3(0.0f);
    s_.static_friction = s_.kinetic_friction = s_.cohesion = 0;
    s_.damping = s_.sleep_velocity = s_.stacking = 0;
    if (iterations > 0) s_.iterations = iterations;
    std::fill(v_.begin(), v_.end(), glm::vec3(0.0f));
    // At rest the prediction is x itself: each pass is pure projection, and
    // the velocities it leaves (the pushes over dt) are discarded.
    for (int k = 0; k < passes; ++k) {
        substep(1.0f);
        std::fill(v_.begin(), v_.end(), glm::vec3(0.0f));
    }
    s_ = keep;
    // The worst overlap left, from fresh neighbour lists.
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

size_t GrainSolver::remove_outside(const glm::vec3& lo, const glm::vec3& hi) {
    size_t out = 0;
    for (size_t i = 0; i < size(); ++i) {
        const glm::vec3 p = x_[i];
        if (p.x < lo.x || p.y < lo.y || p.z < lo.z || p.x > hi.x || p.y > hi.y || p.z > hi.z) continue;
        x_[out] = x_[i], v_[out] = v_[i], r_[out] = r_[i], w_[out] = w_[i];
        ++out;
    }
    size_t removed = size() - out;
    x_.resize(out), v_.resize(out), r_.resize(out), w_.resize(out);
    return removed;
}

size_t GrainSolver::remove_below(float y) {
    size_t out = 0;
    for (size_t i = 0; i < size(); ++i) {
        if (x_[i].y < y) continue;
        x_[out] = x_[i], v_[out] = v_[i], r_[out] = r_[i], w_[out] = w_[i];
        ++out;
    }
    size_t removed = size() - out;
    x_.resize(out), v_.resize(out), r_.resize(out), w_.resize(out);
    return removed;
}

}  // namespace snowfx::grains
