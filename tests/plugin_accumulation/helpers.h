// Small builders and measurements shared by the accumulation tests.
#pragma once

#include "accumulation/heightfield.h"
#include "accumulation/repose.h"
#include "snowfx/common/constants.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace snowfx::plugin::accumulation::test {

inline Heightfield flat_field(int n, double dx, double y = 0.0) {
    Heightfield f(n, n, -0.5 * dx * (n - 1), -0.5 * dx * (n - 1), dx);
    for (float& g : f.ground()) g = float(y);
    f.refresh_top();
    return f;
}

// A field whose ground is `ground(x, z)`.
inline Heightfield field_of(int n, double dx, double x0, double z0, const std::function<double(double, double)>& ground) {
    Heightfield f(n, n, x0, z0, dx);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) f.ground()[f.index(i, j)] = float(ground(x0 + i * dx, z0 + j * dx));
    f.refresh_top();
    return f;
}

// Builds a repose pile by pouring `total_m3` of snow on the centre node in
// `pours` portions, each settled by the repose solver.
inline void pour_pile(Heightfield& f, const ReposeSettings& r, double total_m3, int pours) {
    ReposeSolver solver;
    const size_t centre = f.index(f.nx() / 2, f.nz() / 2);
    const int64_t portion = int64_t(total_m3 / pours / (Heightfield::kQuantum * f.cell_area()));
    for (int p = 0; p < pours; ++p) {
        solver.queue(f, centre, portion);
        solver.place(f, r);
    }
}

inline double deg(double rad) { return rad * 180.0 / snowfx::common::kPi; }
inline double max_slope_deg(const Heightfield& f) { return deg(std::atan(max_snow_slope(f))); }

// Least-squares slope of y against x.
inline double fit_slope(const std::vector<double>& x, const std::vector<double>& y) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(x.size());
    for (size_t k = 0; k < x.size(); ++k) { sx += x[k]; sy += y[k]; sxx += x[k] * x[k]; sxy += x[k] * y[k]; }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Flank angle (degrees) of a pile on flat ground: the snow surface against
// the distance from the snow's centre of mass, fitted over every node whose
// depth lies between 20 % and 80 % of the deepest (the flank, without the
// rounded top and the thin foot), all directions together.
inline double pile_flank_deg(const Heightfield& f) {
    double m = 0, mx = 0, mz = 0, top = 0;
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            const double d = f.depth(f.index(i, j));
            m += d; mx += d * (f.x0() + i * f.dx()); mz += d * (f.z0() + j * f.dx());
            top = std::max(top, d);
        }
    std::vector<double> r, h;
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            const size_t k = f.index(i, j);
            if (f.depth(k) < 0.2 * top || f.depth(k) > 0.8 * top) continue;
            r.push_back(std::hypot(f.x0() + i * f.dx() - mx / m, f.z0() + j * f.dx() - mz / m));
            h.push_back(f.surface(k));
        }
    return deg(std::atan(-fit_slope(r, h)));
}

// Flank angle (degrees) of the snow on a raised rectangular table top
// [x0, x1] x [z0, z1] (the nodes there whose ground is at least `top_y`):
// depth against the distance to the nearest side, the
// median depth per one-cell band of distance, fitted over the bands whose
// median lies between 20 % and 80 % of the deepest band (the snow on a table
// is a hip roof rising from the rim at the repose angle to the flat depth).
inline double rim_flank_deg(const Heightfield& f, double x0, double x1, double z0, double z1, double top_y) {
    std::vector<std::vector<double>> bands;
    for (int j = 0; j < f.nz(); ++j)
        for (int i = 0; i < f.nx(); ++i) {
            const double x = f.x0() + i * f.dx(), z = f.z0() + j * f.dx();
            const double d = std::min({x - x0, x1 - x, z - z0, z1 - z});
            if (d < -1e-9 || f.ground()[f.index(i, j)] < float(top_y)) continue;  // the ground is stored as float
            const size_t band = size_t(std::lround(d / f.dx()));
            if (band >= bands.size()) bands.resize(band + 1);
            bands[band].push_back(f.depth(f.index(i, j)));
        }
    std::vector<double> median(bands.size(), -1);
    double deepest = 0;
    for (size_t d = 0; d < bands.size(); ++d) {
        if (bands[d].size() < 8) continue;
        std::nth_element(bands[d].begin(), bands[d].begin() + bands[d].size() / 2, bands[d].end());
        median[d] = bands[d][bands[d].size() / 2];
        deepest = std::max(deepest, median[d]);
    }
    std::vector<double> x, y;
    for (size_t d = 0; d < bands.size(); ++d)
        if (median[d] >= 0.2 * deepest && median[d] <= 0.8 * deepest) {
            x.push_back(double(d) * f.dx());
            y.push_back(median[d]);
        }
    if (x.size() < 3) return -1;  // no flank to measure
    return deg(std::atan(fit_slope(x, y)));
}

}  // namespace snowfx::plugin::accumulation::test
