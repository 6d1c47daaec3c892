#include "flakes/flake_growth.h"

#include "abi/generator.h"
#include "core/rng.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace snowfx::plugin::flakes {

namespace {
// Steps with fewer wedge cells than this run on one thread: at the measured
// cost of a cell update (docs/flakes.md, "Speed") that is tens of µs of work,
// well above oneTBB's few-µs fork/join cost.
constexpr int64_t kParallelCells = 6000;
constexpr uint64_t kGammaStream = 0x67616d6d61ull;  // "gamma"

std::string num(double v) { std::ostringstream o; o << v; return o.str(); }
}  // namespace

std::string validate(const GrowthParams& p) {
    if (!(p.alpha > 0.0) || !(p.alpha <= 8.0 / 3.0))
        throw InvalidArgument("alpha: expected 0 < alpha <= 8/3 (the explicit diffusion stencil is unstable above), got " + num(p.alpha));
    if (!(p.beta >= 0.0 && p.beta < 1.0))
        throw InvalidArgument("beta: expected 0 <= beta < 1 (background vapour below the ice threshold), got " + num(p.beta));
    if (!(p.gamma >= 0.0 && p.gamma <= 1.0)) throw InvalidArgument("gamma: expected 0 <= gamma <= 1, got " + num(p.gamma));
    if (p.radius < 1 || p.radius > 4000) throw InvalidArgument("radius: expected 1 <= radius <= 4000 cells, got " + std::to_string(p.radius));
    if (!(p.noise >= 0.0 && p.noise < 1.0)) throw InvalidArgument("noise: expected 0 <= noise < 1, got " + num(p.noise));
    if (!(p.gamma_jitter >= 0.0 && p.gamma_jitter <= 1.0))
        throw InvalidArgument("gamma_jitter: expected 0 <= gamma_jitter <= 1, got " + num(p.gamma_jitter));
    if (p.max_steps < 0) throw InvalidArgument("max_steps: expected >= 0, got " + std::to_string(p.max_steps));
    if (p.alpha > 2.0)
        return "alpha = " + num(p.alpha) + " > 2: the centre weight 1 - alpha/2 is negative; s may go below 0";
    return "";
}

double initial_value(const GrowthParams& p, int q, int r) {
    if (p.noise == 0.0) return p.beta;
    const Axial c = canonical_cell({q, r});
    const uint64_t key = (uint64_t(uint32_t(c.q)) << 32) | uint32_t(c.r);
    core::Rng rng(p.seed, core::kStreamFlakes, key);
    const double v = p.beta + p.noise * (2.0 * rng.uniform_double() - 1.0);
    return std::clamp(v, 0.0, 0.999);  // noise never creates ice or negative vapour
}

double gamma_at_step(const GrowthParams& p, int step) {
    if (p.gamma_jitter == 0.0) return p.gamma;
    core::Rng rng(p.seed ^ kGammaStream, core::kStreamFlakes, uint64_t(step));
    return p.gamma * (1.0 + p.gamma_jitter * (2.0 * rng.uniform_double() - 1.0));
}

// ---- FlakeField -------------------------------------------------------------

double FlakeField::s(int q, int r) const {
    const Axial c = canonical_cell({q, r});
    if (c.q >= rows_) return params_.beta;
    return s_[index(c.q, c.r)];
}

int FlakeField::freeze_step(int q, int r) const {
    const Axial c = canonical_cell({q, r});
    if (c.q >= rows_) return -1;
    return freeze_[index(c.q, c.r)];
}

int64_t FlakeField::ice_cells() const {
    int64_t n = 0;
    for (int q = 0; q < rows_; ++q)
        for (int r = 0; r <= q; ++r) {
            if (s_[index(q, r)] < 1.0) continue;
            n += (q == 0) ? 1 : (r == 0 || r == q) ? 6 : 12;  // images of a wedge cell
        }
    return n;
}

double FlakeField::fill_fraction() const {
    const double full = 3.0 * radius_ * (radius_ + 1.0) + 1.0;
    return double(ice_cells()) / full;
}

double FlakeField::ice_extent() const {
    int64_t best = 0;
    for (int q = 0; q < rows_; ++q)
        for (int r = 0; r <= q; ++r)
            if (s_[index(q, r)] >= 1.0) best = std::max(best, norm2(q, r));
    return std::sqrt(double(best));
}

size_t FlakeField::memory_bytes() const {
    return s_.capacity() * sizeof(double) + freeze_.capacity() * sizeof(int32_t);
}

// ---- FlakeGrowth ------------------------------------------------------------

FlakeGrowth::FlakeGrowth(const GrowthParams& p, const std::function<void(const std::string&)>& warn) {
    const std::string w = validate(p);
    if (!w.empty() && warn) warn(w);
    FlakeField& f = field_;
    f.params_ = p;
    f.radius_ = p.radius;
    const int R = p.radius;
    const int64_t R2 = int64_t(R) * R;
    f.rows_ = R + 2;           // rows q = 0 .. R+1 (row R+1 only holds fixed cells)
    f.width_ = (R + 1) + 4;    // columns r = -1 .. R+3
    const int height = f.rows_ + 1;  // plus the ghost row q = -1
    const size_t n = size_t(height) * f.width_;
    f.s_.assign(n, p.beta);
    f.freeze_.assign(n, -1);
    receptive_.assign(n, 0);
    fixed_.assign(n, 0);
    for (int q = -1; q < f.rows_; ++q)
        for (int r = -1; r < f.width_ - 1; ++r)
            if (norm2(q, r) > R2) fixed_[f.index(q, r)] = 1;

    row_end_.assign(f.rows_, 0);
    for (int q = 0; q <= R; ++q) {
        int r = 0;
        while (r <= q && norm2(q, r) <= R2) ++r;
        row_end_[q] = r;
    }
    // Initial condition: seed ice at the centre, β (plus noise) elsewhere.
    for (int q = 0; q <= R; ++q)
        for (int r = 0; r < row_end_[q]; ++r) f.s_[f.index(q, r)] = initial_value(p, q, r);
    f.s_[f.index(0, 0)] = 1.0;
    f.freeze_[f.index(0, 0)] = 0;

    // Ghosts: every out-of-wedge neighbour of an interior wedge cell.
    std::vector<uint8_t> is_ghost(n, 0);
    for (int q = 0; q <= R; ++q)
        for (int r = 0; r < row_end_[q]; ++r)
            for (int k = 0; k < 6; ++k) {
                const int nq = q + kNeighbourDq[k], nr = r + kNeighbourDr[k];
                if (nq >= 0 && nr >= 0 && nr <= nq) continue;
                const int g = f.index(nq, nr);
                if (is_ghost[g]) continue;
                is_ghost[g] = 1;
                const Axial c = canonical_cell({nq, nr});
                ghosts_.push_back({g, f.index(c.q, c.r)});
            }
    receptive_[f.index(0, 0)] = 1;
    for (int k = 0; k < 6; ++k) receptive_[f.index(kNeighbourDq[k], kNeighbourDr[k])] = 1;
    for (auto [g, src] : ghosts_) receptive_[src] |= receptive_[g];
    refresh_ghosts();
    next_ = f.s_;
    row_new_ice_.assign(f.rows_, 0);
    alpha12_ = p.alpha / 12.0;
    finished_ = p.max_steps == 0;
}

void FlakeGrowth::refresh_ghosts() {
    for (auto [g, src] : ghosts_) {
        field_.s_[g] = field_.s_[src];
        receptive_[g] = receptive_[src];
    }
}

bool FlakeGrowth::step() {
    if (finished_) return false;
    FlakeField& f = field_;
    const int R = f.radius_;
    const int t = f.steps_ + 1;
    const double gamma = gamma_at_step(f.params_, t);
    // The disturbance (|s − β| > 0) moves at most one cell per step: without
    // noise, rows beyond hex distance t + 1 are still exactly β and stay so.
    const int last_row = (f.params_.noise == 0.0) ? std::min(R, t + 1) : R;
    const int W = f.width_;
    const int off[6] = {W, 1, -W + 1, -W, -1, W - 1};  // neighbour order of hex_lattice.h
    const double* s = f.s_.data();
    const uint8_t* rec = receptive_.data();
    double* out = next_.data();
    const double a12 = alpha12_;

    auto update_rows = [&](int q0, int q1) {
        for (int q = q0; q < q1; ++q) {
            uint8_t new_ice = 0;
            const int base = f.index(q, 0);
            for (int i = base, end = base + row_end_[q]; i < end; ++i) {
                const double uz = rec[i] ? 0.0 : s[i];
                double d[6];
                for (int k = 0; k < 6; ++k) {
                    const int j = i + off[k];
                    d[k] = (rec[j] ? 0.0 : s[j]) - uz;
                }
                const double u1 = uz + a12 * symmetric_neighbour_sum(d);
                const double v1 = rec[i] ? s[i] + gamma : 0.0;
                const double s1 = u1 + v1;
                out[i] = s1;
                new_ice |= uint8_t(s1 >= 1.0 && s[i] < 1.0);
            }
            row_new_ice_[q] = new_ice;
        }
    };
    int64_t cells = 0;
    for (int q = 0; q <= last_row; ++q) cells += row_end_[q];
    if (cells >= kParallelCells) {
        tbb::parallel_for(tbb::blocked_range<int>(0, last_row + 1, 8),
                          [&](const tbb::blocked_range<int>& br) { update_rows(br.begin(), br.end()); });
    } else {
        update_rows(0, last_row + 1);
    }
    cell_updates_ += cells;

    // New ice: record the freeze step, mark the neighbours receptive, detect
    // ice touching the fixed boundary. Order-free (flags are only set).
    bool touched = false;
    for (int q = 0; q <= last_row; ++q) {
        if (!row_new_ice_[q]) continue;
        const int base = f.index(q, 0);
        for (int i = base, end = base + row_end_[q]; i < end; ++i) {
            if (!(out[i] >= 1.0 && s[i] < 1.0)) continue;
            f.freeze_[i] = t;
            receptive_[i] = 1;
            for (int k = 0; k < 6; ++k) {
                receptive_[i + off[k]] = 1;
                touched |= fixed_[i + off[k]] != 0;
            }
        }
    }
    std::swap(f.s_, next_);
    for (auto [g, src] : ghosts_) receptive_[src] |= receptive_[g];
    refresh_ghosts();
    // next_ (the old state) still holds β on fixed and not-yet-active cells,
    // which is all the next step reads there besides the rows it rewrites.
    f.steps_ = t;
    if (touched) f.reached_boundary_ = true;
    if (touched || t >= f.params_.max_steps) finished_ = true;
    return !finished_;
}

void FlakeGrowth::run(const std::function<void(int)>& on_step) {
    while (step())
        if (on_step) on_step(field_.steps_);
}

FlakeField grow_flake(const GrowthParams& p, const std::function<void(const std::string&)>& warn,
                      const std::function<void(int)>& on_step) {
    FlakeGrowth g(p, warn);
    g.run(on_step);
    return g.take();
}

}  // namespace snowfx::plugin::flakes
