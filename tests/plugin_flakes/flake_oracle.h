// The plain full-grid Reiter automaton: the oracle the wedge implementation is
// checked (and benchmarked) against. Every interior cell of the disc is
// computed every step, the receptive mask is recomputed from s every step,
// no symmetry or disturbed-region shortcut. It shares with the plugin only the
// symmetric neighbour sum (needed for bit-exact agreement; it does not change
// the automaton) and the noise / γ-jitter generators (so both see the same
// noise). Shared by tests/plugin_flakes and bench/bench_plugin_flakes.cpp.
#pragma once

#include "flakes/flake_growth.h"
#include "flakes/hex_lattice.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace snowfx::test {

class FullGridFlake {
public:
    using GrowthParams = plugin::flakes::GrowthParams;
    explicit FullGridFlake(const GrowthParams& p)
        : p_(p), R_(p.radius), L_(int(std::ceil(2.0 * p.radius / std::sqrt(3.0))) + 2), n_(2 * L_ + 1) {
        // Cells q, r in [-L, L]: axial coordinates of the Euclidean disc reach
        // 2R/√3 (q and r of opposite signs), plus a margin of fixed cells.
        s_.assign(size_t(n_) * n_, p.beta);
        next_ = s_;
        interior_.assign(s_.size(), 0);
        const int64_t R2 = int64_t(R_) * R_;
        for (int q = -L_; q <= L_; ++q)
            for (int r = -L_; r <= L_; ++r) {
                if (plugin::flakes::norm2(q, r) > R2) continue;
                interior_[idx(q, r)] = 1;
                s_[idx(q, r)] = plugin::flakes::initial_value(p, q, r);
            }
        s_[idx(0, 0)] = 1.0;
        next_ = s_;
        rec_.assign(s_.size(), 0);
        for (int q = -L_ + 1; q < L_; ++q)
            for (int r = -L_ + 1; r < L_; ++r) {
                if (!interior(q, r)) continue;
                for (int k = 0; k < 6; ++k)
                    if (!interior(q + plugin::flakes::kNeighbourDq[k], r + plugin::flakes::kNeighbourDr[k])) {
                        boundary_ring_.push_back(idx(q, r));
                        break;
                    }
            }
    }

    int radius() const { return R_; }
    int steps() const { return steps_; }
    bool in_grid(int q, int r) const { return q >= -L_ && q <= L_ && r >= -L_ && r <= L_; }
    int extent() const { return L_; }
    bool interior(int q, int r) const { return in_grid(q, r) && interior_[idx(q, r)]; }
    double s(int q, int r) const { return in_grid(q, r) ? s_[idx(q, r)] : p_.beta; }
    bool ice(int q, int r) const { return s(q, r) >= 1.0; }
    bool receptive(int q, int r) const {
        if (ice(q, r)) return true;
        for (int k = 0; k < 6; ++k)
            if (ice(q + plugin::flakes::kNeighbourDq[k], r + plugin::flakes::kNeighbourDr[k])) return true;
        return false;
    }
    // Stop condition: an ice cell neighbours a fixed (non-interior) cell.
    bool touches_boundary() const {
        for (int i : boundary_ring_)
            if (s_[i] >= 1.0) return true;
        return false;
    }
    int64_t ice_cells() const {
        int64_t n = 0;
        for (int q = -L_ + 1; q < L_; ++q)
            for (int r = -L_ + 1; r < L_; ++r) n += interior(q, r) && ice(q, r);
        return n;
    }
    int64_t receptive_cells() const {
        int64_t n = 0;
        for (int q = -L_ + 1; q < L_; ++q)
            for (int r = -L_ + 1; r < L_; ++r) n += interior(q, r) && receptive(q, r);
        return n;
    }
    // M = Σ s over interior cells.
    double mass() const {
        double m = 0;
        for (int q = -L_ + 1; q < L_; ++q)
            for (int r = -L_ + 1; r < L_; ++r)
                if (interior(q, r)) m += s(q, r);
        return m;
    }
    // The predicted ΔM of the next step (docs/flakes.md, exact check 3).
    double predicted_mass_change() const {
        const double g = plugin::flakes::gamma_at_step(p_, steps_ + 1);
        double flux = 0;
        for (int q = -L_ + 1; q < L_; ++q)
            for (int r = -L_ + 1; r < L_; ++r) {
                if (!interior(q, r)) continue;
                const double u = receptive(q, r) ? 0.0 : s(q, r);
                for (int k = 0; k < 6; ++k)
                    if (!interior(q + plugin::flakes::kNeighbourDq[k], r + plugin::flakes::kNeighbourDr[k]))
                        flux += p_.beta - u;
            }
        return g * double(receptive_cells()) + p_.alpha / 12.0 * flux;
    }

    void step() {
        const double g = plugin::flakes::gamma_at_step(p_, steps_ + 1);
        std::vector<uint8_t>& rec = rec_;
        for (int q = -L_; q <= L_; ++q)
            for (int r = -L_; r <= L_; ++r) rec[idx(q, r)] = receptive(q, r);
        const double a12 = p_.alpha / 12.0;
        for (int q = -L_ + 1; q < L_; ++q)
            for (int r = -L_ + 1; r < L_; ++r) {
                const int i = idx(q, r);
                if (!interior_[i]) continue;
                const double uz = rec[i] ? 0.0 : s_[i];
                double d[6];
                for (int k = 0; k < 6; ++k) {
                    const int j = idx(q + plugin::flakes::kNeighbourDq[k], r + plugin::flakes::kNeighbourDr[k]);
                    d[k] = (rec[j] ? 0.0 : s_[j]) - uz;
                }
                const double u1 = uz + a12 * plugin::flakes::symmetric_neighbour_sum(d);
                const double v1 = rec[i] ? s_[i] + g : 0.0;
                next_[i] = u1 + v1;
            }
        std::swap(s_, next_);
        ++steps_;
    }
    // Runs to the stop condition (or max_steps); returns the step count.
    int run() {
        while (steps_ < p_.max_steps) {
            step();
            if (touches_boundary()) break;
        }
        return steps_;
    }

private:
    int idx(int q, int r) const { return (q + L_) * n_ + (r + L_); }
    GrowthParams p_;
    int R_, L_, n_;
    int steps_ = 0;
    std::vector<double> s_, next_;
    std::vector<uint8_t> interior_, rec_;
    std::vector<int> boundary_ring_;  // interior cells with a fixed neighbour
};

}  // namespace snowfx::test
