#include "flakes/flake_image.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace snowfx::plugin::flakes {

namespace {

// Linear interpolation of (s − 1) and relief inside the lattice triangle
// holding the point (x, y) in cell units.
void sample(const FlakeRaster& r, double x, double y, double& f, double& h) {
    const double rf = y / (std::sqrt(3.0) / 2.0), qf = x - 0.5 * rf;
    const int q0 = int(std::floor(qf)), r0 = int(std::floor(rf));
    const double fq = qf - q0, fr = rf - r0;
    int cq[3], cr[3];
    double w[3];
    if (fq + fr <= 1.0) {
        cq[0] = q0; cr[0] = r0; cq[1] = q0 + 1; cr[1] = r0; cq[2] = q0; cr[2] = r0 + 1;
        w[0] = 1 - fq - fr; w[1] = fq; w[2] = fr;
    } else {
        cq[0] = q0 + 1; cr[0] = r0; cq[1] = q0 + 1; cr[1] = r0 + 1; cq[2] = q0; cr[2] = r0 + 1;
        w[0] = 1 - fr; w[1] = fq + fr - 1; w[2] = 1 - fq;
    }
    f = 0;
    h = 0;
    for (int k = 0; k < 3; ++k) {
        f += w[k] * (r.s(cq[k], cr[k]) - 1.0);
        h += w[k] * r.relief(cq[k], cr[k]);
    }
}

}  // namespace

// The largest change of s across a lattice edge: f = s − 1 interpolated
// linearly on triangles of unit edges then changes by at most
// this·2/√3 per cell of distance.
double steepest_edge(const FlakeRaster& r) {
    const int L = r.extent();
    double g = 0;
    for (int q = -L - 1; q <= L; ++q)
        for (int k = -L - 1; k <= L; ++k) {
            const double s0 = r.s(q, k);
            g = std::max({g, std::abs(r.s(q + 1, k) - s0), std::abs(r.s(q, k + 1) - s0), std::abs(r.s(q - 1, k + 1) - s0)});
        }
    return g;
}

FlakeImage render_flake_image(const FlakeRaster& raster, int size) {
    FlakeImage img;
    img.width = img.height = size;
    img.rgb.assign(size_t(size) * size * 3, 0.0f);
    // Frame the ice with a 5 % margin.
    double extent = 1;
    const int L = raster.extent();
    for (int q = -L; q <= L; ++q)
        for (int r = -L; r <= L; ++r)
            if (raster.ice(q, r)) {
                double x, y;
                cell_centre(q, r, x, y);
                extent = std::max(extent, std::hypot(x, y) + 1.0);
            }
    const double half = 1.05 * extent, px = 2 * half / size;
    const double light[3] = {-0.45, 0.55, 0.70};  // towards the upper left, above the flake
    const double bg[3] = {0.010, 0.014, 0.030}, ice[3] = {0.80, 0.88, 1.0};
    const double relief_scale = 3.0;  // exaggerates the relief slopes for shading (cells)
    // A pixel whose centre is farther below the contour than the field can
    // climb to its farthest sub-sample is background in all 9: it is written
    // without sampling them (the same sums, so the same values).
    const double reach = steepest_edge(raster) * 2 / std::sqrt(3.0) * px * std::sqrt(2.0) / 3 * (1 + 1e-9);
    tbb::parallel_for(0, size, [&](int j) {
        for (int i = 0; i < size; ++i) {
            double acc[3] = {0, 0, 0};
            {
                double f, h;
                sample(raster, -half + (i + 0.5) * px, half - (j + 0.5) * px, f, h);
                if (f + reach < 0) {
                    for (int k = 0; k < 9; ++k)
                        for (int c = 0; c < 3; ++c) acc[c] += bg[c];
                    float* p = &img.rgb[(size_t(j) * size + i) * 3];
                    for (int c = 0; c < 3; ++c) p[c] = float(acc[c] / 9.0);
                    continue;
                }
            }
            for (int sj = 0; sj < 3; ++sj)
                for (int si = 0; si < 3; ++si) {
                    const double x = -half + (i + (si + 0.5) / 3.0) * px;
                    const double y = half - (j + (sj + 0.5) / 3.0) * px;  // top row first
                    double f, h;
                    sample(raster, x, y, f, h);
                    if (f < 0) {
                        for (int c = 0; c < 3; ++c) acc[c] += bg[c];
                        continue;
                    }
                    double fx, hx, fy, hy;
                    sample(raster, x + 0.5, y, fx, hx);
                    sample(raster, x, y + 0.5, fy, hy);
                    if (fx < 0) hx = 0;
                    if (fy < 0) hy = 0;
                    double n[3] = {-(hx - h) * 2 * relief_scale, -(hy - h) * 2 * relief_scale, 1.0};
                    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                    const double lambert = std::max(0.0, (n[0] * light[0] + n[1] * light[1] + n[2] * light[2]) / len);
                    const double shade = 0.25 + 0.55 * lambert + 0.25 * h;  // thick ice reads brighter
                    for (int c = 0; c < 3; ++c) acc[c] += ice[c] * shade;
                }
            float* p = &img.rgb[(size_t(j) * size + i) * 3];
            for (int c = 0; c < 3; ++c) p[c] = float(acc[c] / 9.0);
        }
    });
    return img;
}

}  // namespace snowfx::plugin::flakes
