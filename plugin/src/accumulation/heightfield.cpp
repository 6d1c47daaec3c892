#include "accumulation/heightfield.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace snowfx::plugin::accumulation {

Heightfield::Heightfield(int nx, int nz, double x0, double z0, double dx)
    : nx_(nx), nz_(nz), x0_(x0), z0_(z0), dx_(dx) {
    if (nx < 2 || nz < 2) throw std::logic_error("heightfield: expected at least 2x2 nodes");
    if (!(dx > 0)) throw std::logic_error("heightfield: expected a positive cell size");
    ground_.assign(size(), 0.0f);
    snow_.assign(size(), 0);
    top_.assign(size(), 0.0f);
    hits_.assign(size(), 0);
}

void Heightfield::corners(double x, double z, size_t k[4], double w[4]) const {
    const double fx = std::clamp((x - x0_) / dx_, 0.0, double(nx_ - 1));
    const double fz = std::clamp((z - z0_) / dx_, 0.0, double(nz_ - 1));
    const int i = std::min(int(fx), nx_ - 2), j = std::min(int(fz), nz_ - 2);
    const double tx = fx - i, tz = fz - j;
    k[0] = index(i, j); k[1] = k[0] + 1; k[2] = k[0] + size_t(nx_); k[3] = k[2] + 1;
    w[0] = (1 - tx) * (1 - tz); w[1] = tx * (1 - tz); w[2] = (1 - tx) * tz; w[3] = tx * tz;
}

float Heightfield::surface_at(float x, float z, const float* top) const {
    const float fx = std::clamp((x - float(x0_)) / float(dx_), 0.0f, float(nx_ - 1));
    const float fz = std::clamp((z - float(z0_)) / float(dx_), 0.0f, float(nz_ - 1));
    const int i = std::min(int(fx), nx_ - 2), j = std::min(int(fz), nz_ - 2);
    const float tx = fx - float(i), tz = fz - float(j);
    const float* r0 = top + index(i, j);
    const float* r1 = r0 + nx_;
    return (1 - tz) * ((1 - tx) * r0[0] + tx * r0[1]) + tz * ((1 - tx) * r1[0] + tx * r1[1]);
}

float Heightfield::whiteness(size_t k, double hits_to_white) const {
    if (hits_to_white <= 0) return 1.0f;
    return float(std::min(1.0, double(hits_[k]) / (kHitUnit * hits_to_white)));
}

void split_units(int64_t total, const double w[4], int64_t parts[4]) {
    int64_t used = 0;
    for (int c = 0; c < 3; ++c) {
        parts[c] = std::clamp(int64_t(std::floor(double(total) * w[c])), int64_t(0), total - used);
        used += parts[c];
    }
    parts[3] = total - used;
}

void Heightfield::splat(double x, double z, int64_t quanta, int64_t* nodes) const {
    size_t k[4]; double w[4]; int64_t q[4];
    corners(x, z, k, w);
    split_units(quanta, w, q);
    for (int c = 0; c < 4; ++c)
        if (q[c]) __atomic_fetch_add(&nodes[k[c]], q[c], __ATOMIC_RELAXED);
}

void Heightfield::add_hit(double x, double z) {
    size_t k[4]; double w[4]; int64_t q[4];
    corners(x, z, k, w);
    split_units(kHitUnit, w, q);
    for (int c = 0; c < 4; ++c)
        if (q[c]) __atomic_fetch_add(&hits_[k[c]], int32_t(q[c]), __ATOMIC_RELAXED);
}

void Heightfield::refresh_top_around(double x, double z) {
    size_t k[4]; double w[4];
    corners(x, z, k, w);
    for (int c = 0; c < 4; ++c) {
        const float v = float(surface(k[c]));
        // Several threads may store the same value here: use an atomic store.
        __atomic_store(&top_[k[c]], &v, __ATOMIC_RELAXED);
    }
}

void Heightfield::refresh_top_row(int j) {
    for (int i = 0; i < nx_; ++i) {
        const size_t k = index(i, j);
        top_[k] = float(surface(k));
    }
}

void Heightfield::refresh_top() {
    tbb::parallel_for(tbb::blocked_range<int>(0, nz_, 16), [&](const tbb::blocked_range<int>& r) {
        for (int j = r.begin(); j != r.end(); ++j) refresh_top_row(j);
    });
}

int64_t Heightfield::total_snow() const {
    // Integer sums are exact, so the reduction order does not matter.
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, size(), 1 << 16), int64_t(0),
        [&](const tbb::blocked_range<size_t>& r, int64_t s) {
            for (size_t k = r.begin(); k != r.end(); ++k) s += snow_[k];
            return s;
        },
        [](int64_t a, int64_t b) { return a + b; });
}

float Heightfield::max_top() const { return *std::max_element(top_.begin(), top_.end()); }
float Heightfield::min_top() const { return *std::min_element(top_.begin(), top_.end()); }

void Heightfield::transfer(const std::vector<int64_t>& out_x, const std::vector<int64_t>& out_z, int sx, int sz) {
    tbb::parallel_for(tbb::blocked_range<int>(0, nz_, 8), [&](const tbb::blocked_range<int>& r) {
        for (int j = r.begin(); j != r.end(); ++j) {
            for (int i = 0; i < nx_; ++i) {
                const size_t k = index(i, j);
                int64_t d = -out_x[k] - out_z[k];
                const int iu = i - sx, ju = j - sz;  // the neighbours that send to this node
                if (iu >= 0 && iu < nx_) d += out_x[index(iu, j)];
                if (ju >= 0 && ju < nz_) d += out_z[index(i, ju)];
                snow_[k] += d;
            }
            refresh_top_row(j);
        }
    });
}

}  // namespace snowfx::plugin::accumulation
