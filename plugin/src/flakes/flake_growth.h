// Reiter's snow crystal automaton (Chaos, Solitons & Fractals 23, 2005), as
// docs/flakes.md describes it, computed on one 30° wedge.
//
// Each step: a cell is receptive if it is ice (s >= 1) or has an ice
// neighbour; v = s on receptive cells, u = s elsewhere; v' = v + γ;
// u diffuses on every interior cell, u' = u + (α/12)·Σ(u(n) − u); s' = u' + v'.
// Cells beyond the Euclidean radius R are held at β; growth stops when ice
// neighbours one of them (or after max_steps).
//
// Fast path: only the wedge 0 ≤ r ≤ q is stored, with ghost cells outside it
// refreshed from their mirror images each step; only rows the disturbance can
// have reached are updated; rows are split across oneTBB workers when the
// step is large. The neighbour sum is symmetric by construction
// (hex_lattice.h), so the wedge equals the full-grid automaton bit for bit,
// with or without noise, whatever the thread count.
#pragma once

#include "flakes/hex_lattice.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace snowfx::plugin::flakes {

struct GrowthParams {
    double alpha = 1.0;         // diffusion rate; stable for α ≤ 8/3
    double beta = 0.4;          // background vapour level, [0, 1)
    double gamma = 0.001;       // vapour added to receptive cells per step
    int radius = 100;           // Euclidean radius R of the free domain, in cells
    double noise = 0.0;         // background noise amplitude: s0 = β + noise·(2ξ − 1)
    double gamma_jitter = 0.0;  // per-step relative jitter: γ_t = γ·(1 + jitter·(2ξ_t − 1))
    uint64_t seed = 0;
    int max_steps = 200000;     // safety stop for parameter sets that never reach the boundary
};

// Throws InvalidArgument naming the parameter (alpha > 8/3, beta outside
// [0, 1), negative gamma or noise, radius < 1 ...). Returns a warning text
// ("" if none): α > 2 makes the centre weight negative.
std::string validate(const GrowthParams& p);

// The noise and the γ jitter, shared with the full-grid oracle in tests so both
// generate them identically. Noise is keyed by the canonical wedge cell, so a
// noisy flake stays exactly 12-fold symmetric.
double initial_value(const GrowthParams& p, int q, int r);  // interior cells other than the seed
double gamma_at_step(const GrowthParams& p, int step);      // step counts from 1

// A cell value from the wedge, for any cell (via its canonical image).
class FlakeField {
public:
    int radius() const { return radius_; }
    int steps() const { return steps_; }
    bool reached_boundary() const { return reached_boundary_; }
    const GrowthParams& params() const { return params_; }

    // Any (q, r); cells beyond the stored wedge read β (the fixed far field).
    double s(int q, int r) const;
    bool ice(int q, int r) const { return s(q, r) >= 1.0; }
    // Step at which the cell became ice (0 for the seed), −1 if never.
    int freeze_step(int q, int r) const;
    // Full-grid count of ice cells (12-fold images counted) and its ratio to the
    // full hexagon of the same radius, 3R(R+1) + 1.
    int64_t ice_cells() const;
    double fill_fraction() const;
    // Largest Euclidean distance of an ice cell centre from the seed (cells).
    double ice_extent() const;
    size_t memory_bytes() const;

private:
    friend class FlakeGrowth;
    int index(int q, int r) const { return (q + 1) * width_ + (r + 1); }
    int radius_ = 0, rows_ = 0, width_ = 0, steps_ = 0;
    bool reached_boundary_ = false;
    GrowthParams params_;
    std::vector<double> s_;
    std::vector<int32_t> freeze_;
};

class FlakeGrowth {
public:
    // `warn` receives the α > 2 warning (may be empty).
    explicit FlakeGrowth(const GrowthParams& p, const std::function<void(const std::string&)>& warn = {});
    // One step; false once growth has stopped (boundary reached or max_steps).
    bool step();
    // Runs to the stop condition; `on_step` (optional) may throw to cancel.
    void run(const std::function<void(int step)>& on_step = {});
    const FlakeField& field() const { return field_; }
    FlakeField take() { return std::move(field_); }
    // Cell updates done so far (wedge cells actually computed).
    int64_t cell_updates() const { return cell_updates_; }
    bool finished() const { return finished_; }

private:
    void refresh_ghosts();
    FlakeField field_;
    std::vector<double> next_;
    std::vector<uint8_t> receptive_, fixed_;
    std::vector<int> row_end_;  // per row q: interior cells are r in [0, row_end_[q])
    std::vector<std::pair<int, int>> ghosts_;  // (ghost index, canonical source index)
    std::vector<uint8_t> row_new_ice_;
    double alpha12_ = 0;
    int64_t cell_updates_ = 0;
    bool finished_ = false;
};

// Convenience: grow to completion.
FlakeField grow_flake(const GrowthParams& p, const std::function<void(const std::string&)>& warn = {},
                      const std::function<void(int step)>& on_step = {});

}  // namespace snowfx::plugin::flakes
