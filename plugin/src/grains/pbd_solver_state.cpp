// GrainSolver checkpoints (GrainState, pbd_solver.h): the per-grain state
// that carries across substeps, taken and put back whole.
#include "grains/pbd_solver.h"

#include "abi/generator.h"

#include <cmath>
#include <string>

namespace snowfx::plugin::grains {
namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check(bool ok, const std::string& what) {
    if (!ok) throw plugin::InvalidArgument("grain state: " + what);
}

}  // namespace

GrainState GrainSolver::state() const { return {x_, v_, omega_, r_, asleep_, slow_, anchor_, r_max_, substeps_, surface_checked_}; }

void GrainSolver::restore(GrainState s) {
    const size_t n = s.x.size();
    check(s.v.size() == n && s.omega.size() == n && s.r.size() == n && s.asleep.size() == n && s.slow.size() == n &&
              s.anchor.size() == n,
          "x, v, omega, r, asleep, slow and anchor: expected one entry per grain (" + std::to_string(n) + " positions)");
    float r_max = 0;
    for (size_t i = 0; i < n; ++i) {
        check(std::isfinite(s.r[i]) && s.r[i] > 0, "r[" + std::to_string(i) + "]: expected a finite radius > 0");
        check(finite(s.x[i]) && finite(s.v[i]) && finite(s.omega[i]) && finite(s.anchor[i]),
              "grain " + std::to_string(i) + ": expected finite x, v, omega and anchor");
        check(s.asleep[i] <= 1, "asleep[" + std::to_string(i) + "]: expected 0 or 1");
        check(std::isfinite(s.slow[i]) && s.slow[i] >= 0, "slow[" + std::to_string(i) + "]: expected a time >= 0");
        r_max = std::max(r_max, s.r[i]);
    }
    check(std::isfinite(s.r_max) && s.r_max >= r_max, "r_max: expected a finite value >= every radius");
    w_.resize(n);
    for (size_t i = 0; i < n; ++i) w_[i] = inverse_mass(s.r[i]);
    x_ = std::move(s.x), v_ = std::move(s.v), omega_ = std::move(s.omega), r_ = std::move(s.r);
    asleep_ = std::move(s.asleep);
    slow_ = std::move(s.slow);
    anchor_ = std::move(s.anchor);
    r_max_ = s.r_max;
    substeps_ = s.substeps;
    surface_checked_ = s.surface_checked;
    on_steep_.clear();  // a diagnostic of the last substep, not state
    rebuild_sleep_sets(sleepers_.cell());
}

}  // namespace snowfx::plugin::grains
