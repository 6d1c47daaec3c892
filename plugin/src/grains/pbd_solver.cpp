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
    x_.reserve(n), v_.reserve(n), r_.reserve(n), w_.reserve(n), asleep_.reserve(n);
}

void GrainSolver::add_grain(const glm::vec3& position, float radius, const glm::vec3& velocity) {
    require(std::isfinite(radius) && radius > 0, "radius", "a finite number > 0 (m)", radius);
    require(std::isfinite(position.x) && std::isfinite(position.y) && std::isfinite(position.z), "position",
            "finite coordinates", double(position.x + position.y + position.z));
    x_.push_back(position);
    v_.push_back(velocity);
    r_.push_back(radius);
    w_.push_back(1.0f / (radius * radius * radius));  // one density: mass ∝ r³
    asleep_.push_back(0);
    r_max_ = std::max(r_max_, radius);
}

namespace {

// Cell key of a point for the "near an awake grain" test: 21 bits a
// coordinate (cells of a few grain radii: ±1e6 cells reach kilometres).
uint64_t cell_key(const glm::ivec3& c) {
    auto b = [](int v) { return uint64_t(uint32_t(v + (1 << 20)) & 0x1fffffu); };
    return b(c.x) << 42 | b(c.y) << 21 | b(c.z);
}

}  // namespace

// Chooses this substep's active set (awake grains, sleepers woken by them,
// sleepers close enough to be obstacles), copies it into the compact arrays,
// predicts the movers and builds their neighbour lists. Returns false when
// every grain is asleep (nothing to do).
bool GrainSolver::gather_active(float dt) {
    const size_t n = size();
    size_t awake = 0;
    for (size_t i = 0; i < n; ++i) awake += !asleep_[i];
    if (awake == 0) return false;

    // Neighbour reach: the margin covers cohesion's reach and the
    // corrections made during the iterations (Macklin §4).
    const float margin = 2 * r_max_ * s_.cohesion_range * (s_.cohesion > 0) + 0.5f * r_max_;
    const float reach = 2 * r_max_ + margin;
    const float keep = std::max(0.0f, 1.0f - s_.damping * dt);
    auto predicted_step = [&](size_t i) {
        glm::vec3 v = (v_[i] + s_.gravity * dt) * keep;
        glm::vec3 step = v * dt;
        float len = glm::length(step);
        if (len > r_[i]) step *= r_[i] / len;  // tunnelling guard
        return step;
    };

    // Sleepers that may matter: within two reaches of an awake grain's
    // prediction (one to be woken, one more to be an obstacle of a woken
    // grain): those in the 27 cells (of side 2 reach) around an awake cell.
    // When most grains are awake, simply all of them.
    candidate_.assign(n, 1);
    if (awake * 4 < n) {
        const float inv = 1.0f / (2 * reach);
        std::vector<uint64_t> cells;
        cells.reserve(awake);
        for (size_t i = 0; i < n; ++i)
            if (!asleep_[i]) cells.push_back(cell_key(glm::ivec3(glm::floor((x_[i] + predicted_step(i)) * inv))));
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
        for_grains(n, [&](size_t i) {
            candidate_[i] = !asleep_[i] ||
                            std::binary_search(near_awake_.begin(), near_awake_.end(),
                                               cell_key(glm::ivec3(glm::floor(x_[i] * inv))));
        });
    }
    ids_.clear();
    for (size_t i = 0; i < n; ++i)
        if (candidate_[i]) ids_.push_back(uint32_t(i));
    const size_t m = ids_.size();

    // Compact copies; movers predicted, sleepers at rest.
    x_a_.resize(m), p_.resize(m), d_.resize(m), delta_.resize(m), r_a_.resize(m), w_stack_.resize(m);
    count_.resize(m), friction_count_.resize(m), moves_.resize(m), awake_.resize(m), touching_.resize(m);
    host_normal_.resize(m), host_depth_.resize(m), host_lambda_.resize(m), host_spent_.resize(m);
    near_host_.resize(m), friction_weight_.resize(m), host_weight_.resize(m);
    for_grains(m, [&](size_t a) {
        const uint32_t i = ids_[a];
        x_a_[a] = x_[i], r_a_[a] = r_[i];
        awake_[a] = moves_[a] = !asleep_[i];
        d_[a] = moves_[a] ? predicted_step(i) : glm::vec3(0.0f);
        p_[a] = x_a_[a] + d_[a];
    });
    hash_.build(p_, std::max(reach, 1e-6f));
    hash_.pack(p_, r_a_);
    // Wake: a sleeper within an awake grain's reach (the neighbour relation
    // is symmetric, so its own list, against the awake grains, decides).
    std::vector<uint8_t> asleep_near(m);
    for_grains(m, [&](size_t a) { asleep_near[a] = !awake_[a]; });
    neighbour_lists(hash_, p_, r_a_, margin, asleep_near.data(), nbr_);
    for_grains(m, [&](size_t a) {
        if (awake_[a]) return;
        for (uint32_t k = nbr_.offset[a], e = nbr_.offset[a + 1]; k < e; ++k)
            if (awake_[nbr_.list[k]]) {
                moves_[a] = 1;
                // From rest: one substep of gravity (the margin covers it).
                d_[a] = predicted_step(ids_[a]);
                return;
            }
    });
    for_grains(m, [&](size_t a) { p_[a] = x_a_[a] + d_[a]; });
    neighbour_lists(hash_, p_, r_a_, margin, moves_.data(), nbr_);

    // Within a substep a grain moves at most r by prediction and at most
    // 2 ω r per iteration by its contacts (an averaged correction never
    // exceeds the deepest overlap, under 2 r): beyond that reach plus its
    // own radius it cannot touch the host before the next substep.
    const float host_reach = 2.0f + 2.0f * s_.relaxation * float(s_.iterations);
    for_grains(m, [&](size_t a) {
        touching_[a] = 0;
        count_[a] = friction_count_[a] = 0;
        delta_[a] = glm::vec3(0.0f);
        host_lambda_[a] = host_spent_[a] = 0;
        host_depth_[a] = -1;
        near_host_[a] = moves_[a] && host_ && host_->distance(x_a_[a]) < host_reach * r_a_[a];
    });
    return true;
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
    for_grains(ids_.size(), [&](size_t i) {
        if (!moves_[i]) return;
        glm::vec3 d = d_[i];
        if (count_[i]) {
            d += delta_[i] * (omega / float(count_[i]));
            touching_[i] = 1;
        }
        host_depth_[i] = -1;
        if (near_host_[i]) {
            glm::vec3 nrm;
            float depth = r_a_[i] - host_->distance_and_normal(x_a_[i] + d, nrm);
            if (depth > -kTouch * r_a_[i]) {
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
// slide 15 r in 1 s (bench_plugin_grains_slope). Each budget is charged with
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
    auto budgeted = [](float len, float lambda, float spent, float ms, float mk) {
        if (spent + len <= ms * lambda) return len;
        return std::clamp(mk * lambda - spent, 0.0f, len);
    };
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

SubstepStats GrainSolver::finish(float dt) {
    const float sleep2 = s_.sleep_velocity * s_.sleep_velocity;
    const float inv_dt = 1.0f / dt;
    const size_t m = ids_.size();
    for_grains(m, [&](size_t a) {
        if (!moves_[a]) return;
        const uint32_t i = ids_[a];
        glm::vec3 v = d_[a] * inv_dt;
        if (touching_[a] && glm::dot(v, v) < sleep2) {
            v_[i] = glm::vec3(0.0f);
            asleep_[i] = 1;  // keeps x until woken
            return;
        }
        asleep_[i] = 0;
        v_[i] = v;
        x_[i] += d_[a];
    });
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
    if (!gather_active(dt)) {
        SubstepStats st;
        st.sleeping = size();
        return st;
    }
    const size_t slots = nbr_.list.size();
    depth_.assign(slots, -1.0f);
    lambda_.assign(slots, 0.0f);
    spent_.assign(slots, 0.0f);
    scale_masses(r_max_);
    for (int it = 0; it < s_.iterations; ++it) {
        solve_contacts();
        apply_and_collide();
        solve_friction();
    }
    return finish(dt);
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
    s_.gravity = glm::vec3(0.0f);
    s_.static_friction = s_.kinetic_friction = s_.cohesion = 0;
    s_.damping = s_.sleep_velocity = s_.stacking = 0;
    if (iterations > 0) s_.iterations = iterations;
    std::fill(v_.begin(), v_.end(), glm::vec3(0.0f));
    std::fill(asleep_.begin(), asleep_.end(), uint8_t(0));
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
    std::fill(v_.begin(), v_.end(), glm::vec3(0.0f));
    std::fill(asleep_.begin(), asleep_.end(), uint8_t(0));
    return worst;
}

size_t GrainSolver::remove_outside(const glm::vec3& lo, const glm::vec3& hi) {
    size_t out = 0;
    for (size_t i = 0; i < size(); ++i) {
        const glm::vec3 p = x_[i];
        if (p.x < lo.x || p.y < lo.y || p.z < lo.z || p.x > hi.x || p.y > hi.y || p.z > hi.z) continue;
        x_[out] = x_[i], v_[out] = v_[i], r_[out] = r_[i], w_[out] = w_[i], asleep_[out] = asleep_[i];
        ++out;
    }
    size_t removed = size() - out;
    x_.resize(out), v_.resize(out), r_.resize(out), w_.resize(out), asleep_.resize(out);
    return removed;
}

size_t GrainSolver::remove_below(float y) {
    size_t out = 0;
    for (size_t i = 0; i < size(); ++i) {
        if (x_[i].y < y) continue;
        x_[out] = x_[i], v_[out] = v_[i], r_[out] = r_[i], w_[out] = w_[i], asleep_[out] = asleep_[i];
        ++out;
    }
    size_t removed = size() - out;
    x_.resize(out), v_.resize(out), r_.resize(out), w_.resize(out), asleep_.resize(out);
    return removed;
}

}  // namespace snowfx::grains
