#include "accumulation/repose.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

namespace snowfx::accumulation {
namespace {

// Central difference along z at node (i, j) (one-sided at the border), per metre.
inline double slope_z(const Heightfield& f, const float* top, int i, int j) {
    const int jm = std::max(j - 1, 0), jp = std::min(j + 1, f.nz() - 1);
    return (double(top[f.index(i, jp)]) - double(top[f.index(i, jm)])) / (double(jp - jm) * f.dx());
}
inline double slope_x(const Heightfield& f, const float* top, int i, int j) {
    const int im = std::max(i - 1, 0), ip = std::min(i + 1, f.nx() - 1);
    return (double(top[f.index(ip, j)]) - double(top[f.index(im, j)])) / (double(ip - im) * f.dx());
}

// Flux (quanta, signed along the edge axis) across an edge from node a to its
// +axis neighbour b, given the across gradient g_along and the tangential one.
inline int64_t edge_flux(double g_along, double g_across, double tan_repose, double relax, double dx,
                         int64_t snow_a, int64_t snow_b) {
    const double g2 = g_along * g_along + g_across * g_across;
    if (g2 <= tan_repose * tan_repose || g_along == 0.0) return 0;
    const double g = std::sqrt(g2);
    // The along-edge part of the gradient excess, as a height to move across.
    const double excess = std::fabs(g_along) * (1.0 - tan_repose / g);
    const double height = relax * 0.5 * excess * dx;
    int64_t q = int64_t(height / Heightfield::kQuantum);
    // Snow moves downhill: from b to a when b is higher (g_along > 0).
    const int64_t source_snow = g_along > 0 ? snow_b : snow_a;
    q = std::min(q, source_snow / 4);
    return g_along > 0 ? -q : q;
}

}  // namespace

double edge_gradient_x(const Heightfield& f, int i, int j) {
    const float* top = f.top().data();
    const double gx = (double(top[f.index(i + 1, j)]) - double(top[f.index(i, j)])) / f.dx();
    const double gz = 0.5 * (slope_z(f, top, i, j) + slope_z(f, top, i + 1, j));
    return std::sqrt(gx * gx + gz * gz);
}
double edge_gradient_z(const Heightfield& f, int i, int j) {
    const float* top = f.top().data();
    const double gz = (double(top[f.index(i, j + 1)]) - double(top[f.index(i, j)])) / f.dx();
    const double gx = 0.5 * (slope_x(f, top, i, j) + slope_x(f, top, i, j + 1));
    return std::sqrt(gx * gx + gz * gz);
}

int64_t ReposeSolver::sweep(Heightfield& f, const ReposeSettings& s) {
    const int nx = f.nx(), nz = f.nz();
    const double dx = f.dx();
    const double tan_r = std::tan(s.angle_deg * M_PI / 180.0);
    flux_x_.resize(f.size());
    flux_z_.resize(f.size());
    const float* top = f.top().data();
    const int64_t* snow = f.snow().data();

    // Pass 1: edge fluxes from the current surface (read-only).
    const int64_t moved = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, nz, 8), int64_t(0),
        [&](const tbb::blocked_range<int>& r, int64_t sum) {
            for (int j = r.begin(); j != r.end(); ++j) {
                for (int i = 0; i < nx; ++i) {
                    const size_t k = f.index(i, j);
                    int64_t fx = 0, fz = 0;
                    if (i + 1 < nx) {
                        const double ga = (double(top[k + 1]) - double(top[k])) / dx;
                        const double gc = 0.5 * (slope_z(f, top, i, j) + slope_z(f, top, i + 1, j));
                        fx = edge_flux(ga, gc, tan_r, s.relax, dx, snow[k], snow[k + 1]);
                    }
                    if (j + 1 < nz) {
                        const double ga = (double(top[k + size_t(nx)]) - double(top[k])) / dx;
                        const double gc = 0.5 * (slope_x(f, top, i, j) + slope_x(f, top, i, j + 1));
                        fz = edge_flux(ga, gc, tan_r, s.relax, dx, snow[k], snow[k + size_t(nx)]);
                    }
                    flux_x_[k] = fx;
                    flux_z_[k] = fz;
                    sum += std::abs(fx) + std::abs(fz);
                }
            }
            return sum;
        },
        [](int64_t a, int64_t b) { return a + b; });
    if (moved == 0) return 0;

    // Pass 2: apply (each node sums its four edges; integer, exact).
    f.transfer(flux_x_, flux_z_, 1, 1);
    return moved;
}

int ReposeSolver::relax(Heightfield& f, const ReposeSettings& s, int max_sweeps, int64_t tolerance) {
    int n = 0;
    while (n < max_sweeps) {
        ++n;
        if (sweep(f, s) <= tolerance) break;
    }
    return n;
}

}  // namespace snowfx::accumulation
