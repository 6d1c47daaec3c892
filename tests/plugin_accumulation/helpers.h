// Small builders shared by the accumulation tests.
#pragma once

#include "accumulation/heightfield.h"
#include "accumulation/repose.h"

#include <cmath>

namespace snowfx::accumulation::test {

inline Heightfield flat_field(int n, double dx, double y = 0.0) {
    Heightfield f(n, n, -0.5 * dx * (n - 1), -0.5 * dx * (n - 1), dx);
    for (float& g : f.ground()) g = float(y);
    f.refresh_top();
    return f;
}

// Builds a repose pile by pouring `total_m3` of snow on the centre node in
// `pours` portions, relaxing between portions, then relaxing to rest.
inline void pour_pile(Heightfield& f, const ReposeSettings& r, double total_m3, int pours) {
    ReposeSolver solver;
    const double cx = 0.5 * (f.x0() + f.x1()), cz = 0.5 * (f.z0() + f.z1());
    const int64_t portion = int64_t(total_m3 / pours / (Heightfield::kQuantum * f.cell_area()));
    for (int p = 0; p < pours; ++p) {
        f.deposit(cx, cz, portion);
        f.refresh_top();
        solver.relax(f, r, 50);
    }
    solver.relax(f, r, 200000, 0);
}

inline double deg(double rad) { return rad * 180.0 / M_PI; }

}  // namespace snowfx::accumulation::test
