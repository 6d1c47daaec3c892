#include "accumulation/drift.h"
#include "snowfx/common/constants.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::accumulation {

int64_t DriftSolver::sweep(Heightfield& f, const DriftSettings& s) {
    const double norm = std::fabs(s.wind_x) + std::fabs(s.wind_z);
    if (!(norm > 0)) return 0;
    const int nx = f.nx(), nz = f.nz();
    const double ax = std::fabs(s.wind_x) / norm, az = std::fabs(s.wind_z) / norm;
    const int sx = s.wind_x > 0 ? 1 : -1, sz = s.wind_z > 0 ? 1 : -1;
    const double tan_t = std::tan(s.threshold_deg * common::kPi / 180.0);
    const double dx = f.dx();
    out_x_.resize(f.size());
    out_z_.resize(f.size());
    const float* top = f.top().data();
    const int64_t* snow = f.snow().data();

    auto outflow = [&](size_t k, size_t down, double weight) -> int64_t {
        const double slope = (double(top[k]) - double(top[down])) / dx;  // > 0: descends downwind
        if (slope <= tan_t || weight == 0.0) return 0;
        const double height = s.rate * weight * 0.5 * (slope - tan_t) * dx;
        return std::min(int64_t(height / Heightfield::kQuantum), int64_t(double(snow[k]) * weight * 0.5));
    };

    const int64_t moved = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, nz, 8), int64_t(0),
        [&](const tbb::blocked_range<int>& r, int64_t sum) {
            for (int j = r.begin(); j != r.end(); ++j) {
                for (int i = 0; i < nx; ++i) {
                    const size_t k = f.index(i, j);
                    const int id = i + sx, jd = j + sz;
                    out_x_[k] = (id >= 0 && id < nx) ? outflow(k, f.index(id, j), ax) : 0;
                    out_z_[k] = (jd >= 0 && jd < nz) ? outflow(k, f.index(i, jd), az) : 0;
                    sum += out_x_[k] + out_z_[k];
                }
            }
            return sum;
        },
        [](int64_t a, int64_t b) { return a + b; });
    if (moved == 0) return 0;

    f.transfer(out_x_, out_z_, sx, sz);
    return moved;
}

}  // namespace snowfx::plugin::accumulation
