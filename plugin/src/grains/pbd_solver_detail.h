// Helpers shared by the solver's files (pbd_solver.cpp, pbd_jacobi.cpp,
// pbd_gauss_seidel.cpp); not part of the solver's interface.
#pragma once

#include "grains/pbd_solver.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>

namespace snowfx::plugin::grains::detail {

template <class F>
void for_grains(size_t n, F&& f) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 2048), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) f(i);
    });
}

// Free flight's longest sweep, in neighbour reaches (pbd_solver.cpp,
// choose_free_flights; the active set gathers the sleepers along it).
constexpr float kMaxFreeStep = 64;

// Gap (fraction of the contact distance) within which a contact still
// counts as touching for friction.
constexpr float kTouch = 0.01f;

// Coulomb's bound on the tangential correction `len` a contact asks for,
// given its normal correction λ over the substep and what its budget has
// already spent: static (all of it) while spent + len <= μs λ, else kinetic
// (at most μk λ in total over the substep).
inline float budgeted(float len, float lambda, float spent, float mu_s, float mu_k) {
    if (spent + len <= mu_s * lambda) return len;
    return std::clamp(mu_k * lambda - spent, 0.0f, len);
}

}  // namespace snowfx::plugin::grains::detail

namespace snowfx::plugin::grains {

inline bool GrainSolver::host_out_of_reach(uint32_t a, const glm::vec3& d) const {
    return host_start_[a] - 2.0f * glm::length(d) > r_a_[a] * (1 + detail::kTouch);
}

}  // namespace snowfx::plugin::grains
