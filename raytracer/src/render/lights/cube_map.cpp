#include "render/lights/cube_map.h"

#include "render/perf/half_float.h"
#include "render/sampling/sampling.h"
#include "render/perf/simd8.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace snowfx::render {

namespace {

int log2_exact(int v) {
    int s = 0;
    while ((1 << s) < v) ++s;
    return s;
}

// Face coordinates are components k + 1 and k + 2 (mod 3) over component k.
constexpr int kNext[3] = {1, 2, 0}, kAfter[3] = {2, 0, 1};

// The unnormalised direction e of face coordinates (a, b): e[k] = ±1.
inline glm::vec3 face_point(int face, float a, float b) {
    const int k = face >> 1;
    float e[3];
    e[k] = face & 1 ? -1.0f : 1.0f;
    e[kNext[k]] = a;
    e[kAfter[k]] = b;
    return {e[0], e[1], e[2]};
}

// ∫∫ da db / (1 + a² + b²)^{3/2} over [0, a] × [0, b] (the solid angle a face
// rectangle subtends from the cube's centre).
double corner_solid_angle(double a, double b) { return std::atan2(a * b, std::sqrt(1 + a * a + b * b)); }

}  // namespace

CubeMap::CubeMap(int face_size, int sampling_block, const std::function<glm::vec3(const glm::vec3&)>& radiance)
    : n_(face_size) {
    const auto power_of_two = [](int v) { return v >= 1 && (v & (v - 1)) == 0; };
    if (!power_of_two(face_size) || !power_of_two(sampling_block) || sampling_block > face_size)
        throw std::invalid_argument("cube map: face size and sampling block must be powers of two, block <= face size");
    block_shift_ = log2_exact(sampling_block);
    p_ = n_ + 2;
    const int n = n_, bps = face_size >> block_shift_;  // blocks per face side
    std::vector<double> omega(size_t(n) * n);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) omega[size_t(j) * n + i] = texel_solid_angle(i, j);

    // Every face's texels and its border ring (i or j = -1 or n: centres
    // continued past the edge, on the neighbouring faces).
    std::vector<glm::vec3> L(size_t(6) * p_ * p_);
    double lum = 0, total_omega = 0;
    float max_value = 0;
    for (int face = 0; face < 6; ++face)
        for (int j = -1; j <= n; ++j)
            for (int i = -1; i <= n; ++i) {
                const size_t t = padded(face, i, j);
                L[t] = glm::max(radiance(texel_centre(face, i, j)), glm::vec3(0));
                max_value = std::max(max_value, max_component(L[t]));
                if (i < 0 || j < 0 || i == n || j == n) continue;
                const double w = omega[size_t(j) * n + i];
                lum += w * luminance(L[t]);
                total_omega += w;
            }
    mean_luminance_ = float(lum / total_omega);
    // Per block: Σ over its texels of dω · the largest max component of the
    // texel and its eight neighbours (the border ring included): the
    // interpolated radiance reaches half a texel into a black neighbour, and
    // the density must not be 0 where it is not.
    std::vector<float> weight(size_t(6) * bps * bps, 0.0f);
    for (int face = 0; face < 6; ++face)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                float m = 0;
                for (int jj = j - 1; jj <= j + 1; ++jj)
                    for (int ii = i - 1; ii <= i + 1; ++ii) m = std::max(m, max_component(L[padded(face, ii, jj)]));
                weight[(size_t(face) * bps + (j >> block_shift_)) * bps + (i >> block_shift_)] +=
                    float(omega[size_t(j) * n + i] * m);
            }

    // The grid's (u, v) ∈ [0, 1)² is (a, face + b) scaled: (a, b) area 6 · 4 = 24.
    // Each block's density (∝ its weight) goes into its texels' spare 16
    // bits as a half relative to the largest, and the CDF is built from
    // those rounded values: a sample reads its radiance and density in one
    // load, and the density it reads is the one it was drawn with (up to
    // float rounding).
    const float max_weight = *std::max_element(weight.begin(), weight.end());
    std::vector<uint16_t> block_half(weight.size(), 0);
    std::vector<float> rounded(weight.size(), 0.0f);
    for (size_t k = 0; k < weight.size() && max_weight > 0; ++k) {
        block_half[k] = half_from_unit(weight[k] / max_weight);
        rounded[k] = half_to_float(block_half[k]);
    }
    dist_ = std::make_unique<Distribution2D>(rounded, bps, 6 * bps);
    // bin_pdf(k) = rounded[k] / (mean of rounded); per unit (a, b) area: / 24.
    double rounded_sum = 0;
    for (float r : rounded) rounded_sum += r;
    pdf_scale_ = rounded_sum > 0 ? float(double(weight.size()) / (24 * rounded_sum)) : 1.0f / 24;
    if (rounded_sum == 0) std::fill(block_half.begin(), block_half.end(), uint16_t(0x3C00));  // uniform: 1.0

    half_scale_ = max_value > 0 ? max_value : 1.0f;
    texels_.resize(L.size());
    for (int face = 0; face < 6; ++face)
        for (int j = -1; j <= n; ++j)
            for (int i = -1; i <= n; ++i) {
                const size_t t = padded(face, i, j);
                const glm::vec3 v = L[t] / half_scale_;
                const bool inside = i >= 0 && j >= 0 && i < n && j < n;  // the ring carries no density
                const uint16_t density =
                    inside ? block_half[(size_t(face) * bps + (j >> block_shift_)) * bps + (i >> block_shift_)] : 0;
                texels_[t] = uint64_t(half_from_unit(v.x)) | uint64_t(half_from_unit(v.y)) << 16 |
                             uint64_t(half_from_unit(v.z)) << 32 | uint64_t(density) << 48;
            }
}

glm::vec3 CubeMap::direction(int face, float a, float b) { return glm::normalize(face_point(face, a, b)); }

glm::vec3 CubeMap::texel_centre(int face, int i, int j) const {
    const float s = 2.0f / float(n_);
    return direction(face, -1 + s * (float(i) + 0.5f), -1 + s * (float(j) + 0.5f));
}

double CubeMap::texel_solid_angle(int i, int j) const {
    const double s = 2.0 / n_, a0 = -1 + s * i, a1 = a0 + s, b0 = -1 + s * j, b1 = b0 + s;
    return corner_solid_angle(a1, b1) - corner_solid_angle(a0, b1) - corner_solid_angle(a1, b0) +
           corner_solid_angle(a0, b0);
}

// The kernels below (corner, locate_k, sample_k) are written once over the
// float type F (float for one lane, simd::f8 for eight; I its integer
// lanes), so the single and the batched calls agree by construction:
// selects, not indexed loads, for the major axis, and every product that
// feeds a sum spelled simd::fmadd (docs/renderer.md, "Writing a kernel once").
template <class F, class I>
void CubeMap::corner(I face, F X, F Y, I* corner, F* tx, F* ty) const {
    // Texel i's centre is at X = i + 1/2: the corners are i0 = floor(X - 1/2)
    // and i0 + 1, i.e. int(X + 1/2) - 1 ∈ [-1, n - 1] (X + 1/2 > 0), the
    // border ring holding i0 = -1 and i0 + 1 = n. The clamps keep NaN and
    // rounding inside, as locate's do.
    const F xh = X + 0.5f, yh = Y + 0.5f;
    const I lo = I{}, hi = I{} + n_;
    const I ip = simd::clamp(simd::to_int(xh), lo, hi), jp = simd::clamp(simd::to_int(yh), lo, hi);
    const F one = simd::broadcast<F>(1.0f), zero = simd::broadcast<F>(0.0f);
    *tx = simd::min(one, simd::max(zero, xh - simd::to_float(ip)));
    *ty = simd::min(one, simd::max(zero, yh - simd::to_float(jp)));
    *corner = padded_index(face, ip - 1, jp - 1);
}

inline glm::vec3 CubeMap::radiance_at(const Footprint& fp) const {
    const uint64_t* t = &texels_[size_t(fp.corner)];
    const half4::f4 a = half4::to_float(t[0]), b = half4::to_float(t[1]), c = half4::to_float(t[p_]),
                    d = half4::to_float(t[p_ + 1]);
    const float sx = 1 - fp.tx, sy = 1 - fp.ty;
    const half4::f4 L = half_scale_ * (sy * (sx * a + fp.tx * b) + fp.ty * (sx * c + fp.tx * d));
    return {L[0], L[1], L[2]};
}

inline void CubeMap::prefetch(const Footprint& fp) const {
    __builtin_prefetch(&texels_[size_t(fp.corner)]);
    __builtin_prefetch(&texels_[size_t(fp.corner + p_)]);
}

// The major axis by selects, not branches: escaped rays come from every
// direction, and a mispredicted axis costs more than the lookup itself.
// Out: the texel index, 1 / |d[k]| and the footprint's corner and weights.
template <class F, class I>
void CubeMap::locate_k(F x, F y, F z, I* texel, F* inv_major, I* fp_corner, F* tx, F* ty) const {
    const F ax = simd::abs(x), ay = simd::abs(y), az = simd::abs(z);
    const auto x_major = (ax >= ay) & (ax >= az), y_major = (!x_major) & (ay >= az);
    const F major = simd::select(x_major, x, simd::select(y_major, y, z));
    const F p = simd::select(x_major, y, simd::select(y_major, z, x));
    const F q = simd::select(x_major, z, simd::select(y_major, x, y));
    const I axis = 2 - 2 * simd::ones(x_major) - simd::ones(y_major);  // 0 for x, 1 for y, 2 for z
    const I face = 2 * axis + simd::ones(major < 0.0f);
    const F h = simd::broadcast<F>(0.5f * float(n_));
    const F inv = 1.0f / simd::abs(major), s = inv * h;
    // X = (a + 1) n/2 with a = p / |major|; the clamps keep rounding (and NaN) inside.
    const F X = simd::fmadd(p, s, h), Y = simd::fmadd(q, s, h);
    const I lo = I{}, hi = I{} + (n_ - 1);
    const I i = simd::clamp(simd::to_int(X), lo, hi), j = simd::clamp(simd::to_int(Y), lo, hi);
    *texel = padded_index(face, i, j);
    *inv_major = inv;
    corner(face, X, Y, fp_corner, tx, ty);
}

inline CubeMap::Ref CubeMap::locate(const glm::vec3& d) const {
    Ref r;
    locate_k(d.x, d.y, d.z, &r.texel, &r.inv_major, &r.fp.corner, &r.fp.tx, &r.fp.ty);
    return r;
}

inline float CubeMap::texel_pdf(uint64_t h) const { return half_to_float(uint32_t(h >> 48)) * pdf_scale_; }

CubeMap::Texel CubeMap::texel(const glm::vec3& dir) const {
    const Ref r = locate(dir);
    return {r.texel / (p_ * p_), r.texel % p_ - 1, r.texel / p_ % p_ - 1};
}

glm::vec3 CubeMap::radiance(const glm::vec3& dir) const { return radiance_at(locate(dir).fp); }

float CubeMap::pdf(const glm::vec3& dir) const {
    const Ref r = locate(dir);
    return texel_pdf(texels_[size_t(r.texel)]) * (r.inv_major * r.inv_major * r.inv_major);
}

glm::vec3 CubeMap::radiance_pdf(const glm::vec3& dir, float* pdf) const {
    const Ref r = locate(dir);
    *pdf = texel_pdf(texels_[size_t(r.texel)]) * (r.inv_major * r.inv_major * r.inv_major);
    return radiance_at(r.fp);
}

// sample_texel() after the CDF: (su, v) the grid point; out the texel
// index, the unit direction, the Jacobian and the footprint.
template <class F, class I>
void CubeMap::sample_k(F su, F v, I* texel, F* jacobian, F* dx, F* dy, F* dz, I* fp_corner, F* tx, F* ty) const {
    const F fv = 6.0f * v;
    const I face = simd::min(simd::to_int(fv), I{} + 5);
    const F sv = fv - simd::to_float(face);  // su = (a + 1) / 2, sv = (b + 1) / 2
    const F X = su * float(n_), Y = sv * float(n_);
    const I hi = I{} + (n_ - 1);
    const I i = simd::min(simd::to_int(X), hi), j = simd::min(simd::to_int(Y), hi);
    const F a = 2.0f * su - 1.0f, b = 2.0f * sv - 1.0f;  // products by 2: exact
    // face_point() by selects.
    const I axis = face >> 1;
    const auto x_axis = axis == 0, y_axis = axis == 1;
    const F sgn = simd::select((face & 1) != 0, simd::broadcast<F>(-1.0f), simd::broadcast<F>(1.0f));
    const F ex = simd::select(x_axis, sgn, simd::select(y_axis, b, a));
    const F ey = simd::select(x_axis, a, simd::select(y_axis, sgn, b));
    const F ez = simd::select(x_axis, b, simd::select(y_axis, a, sgn));
    const F len2 = simd::dot3(ex, ey, ez, ex, ey, ez), len = simd::sqrt(len2), inv = 1.0f / len;
    *jacobian = len2 * len;
    *dx = ex * inv;
    *dy = ey * inv;
    *dz = ez * inv;
    *texel = padded_index(face, i, j);
    corner(face, X, Y, fp_corner, tx, ty);
}

inline int CubeMap::sample_texel(glm::vec2 u, glm::vec3* dir, float* jacobian, Footprint* fp) const {
    float grid_pdf;  // unused: the block's density is what the texel holds
    const glm::vec2 uv = dist_->sample(u, &grid_pdf);
    int texel;
    sample_k(uv.x, uv.y, &texel, jacobian, &dir->x, &dir->y, &dir->z, &fp->corner, &fp->tx, &fp->ty);
    return texel;
}

glm::vec3 CubeMap::sample(glm::vec2 u, float* pdf, glm::vec3* L) const {
    glm::vec3 dir;
    float jacobian;
    Footprint fp;
    // The block's (a, b) density times the Jacobian (1 + a² + b²)^{3/2}. From the
    // texel pdf() reads, not the CDF steps (equal up to their rounding, ~1e-5):
    // a sample and a ray escaping along it then get the same density.
    const uint64_t h = texels_[size_t(sample_texel(u, &dir, &jacobian, &fp))];
    *pdf = texel_pdf(h) * jacobian;
    *L = radiance_at(fp);
    return dir;
}

void CubeMap::sample_many(int n, const glm::vec2* u, glm::vec3* dirs, float* pdf, glm::vec3* L) const {
    float su[kBatch], v[kBatch], jacobian[kBatch], dx[kBatch], dy[kBatch], dz[kBatch];
    int32_t texel[kBatch];
    Footprint fp[kBatch];
    simd::for_chunks<kBatch>(n, [&](int base, int m, int m8) {
        for (int k = 0; k < m8; ++k) {  // the CDF's dependent loads, lane by lane
            float grid_pdf;  // unused: the block's density is what the texel holds
            const glm::vec2 uv = dist_->sample(u[base + std::min(k, m - 1)], &grid_pdf);
            su[k] = uv.x;
            v[k] = uv.y;
        }
        sample_lanes(m8, su, v, texel, jacobian, dx, dy, dz, fp);
        for (int k = 0; k < m; ++k) prefetch(fp[k]);
        for (int k = 0; k < m; ++k) {
            dirs[base + k] = {dx[k], dy[k], dz[k]};
            pdf[base + k] = texel_pdf(texels_[size_t(texel[k])]) * jacobian[k];
            L[base + k] = radiance_at(fp[k]);
        }
    });
}

// locate() of the lanes [0, n), n a multiple of 8, eight at a time.
void CubeMap::locate_lanes(int n, const float* dx, const float* dy, const float* dz, int32_t* texel,
                           float* inv_major, Footprint* fp) const {
    for (int k = 0; k < n; k += 8) {
        simd::i8 t, c;
        simd::f8 inv, tx, ty;
        locate_k(simd::load(dx + k), simd::load(dy + k), simd::load(dz + k), &t, &inv, &c, &tx, &ty);
        std::memcpy(texel + k, &t, sizeof t);
        simd::store(inv_major + k, inv);
        for (int l = 0; l < 8; ++l) fp[k + l] = {c[l], tx[l], ty[l]};
    }
}

// sample_texel() after the CDF of the lanes [0, n), n a multiple of 8, eight at a time.
void CubeMap::sample_lanes(int n, const float* su, const float* v, int32_t* texel, float* jacobian, float* dx,
                           float* dy, float* dz, Footprint* fp) const {
    for (int k = 0; k < n; k += 8) {
        simd::i8 t, c;
        simd::f8 jac, x, y, z, tx, ty;
        sample_k(simd::load(su + k), simd::load(v + k), &t, &jac, &x, &y, &z, &c, &tx, &ty);
        std::memcpy(texel + k, &t, sizeof t);
        simd::store(jacobian + k, jac);
        simd::store(dx + k, x);
        simd::store(dy + k, y);
        simd::store(dz + k, z);
        for (int l = 0; l < 8; ++l) fp[k + l] = {c[l], tx[l], ty[l]};
    }
}

void CubeMap::radiance_pdf_many(int n, const glm::vec3* dirs, glm::vec3* L, float* pdf) const {
    float dx[kBatch], dy[kBatch], dz[kBatch], inv[kBatch];
    int32_t texel[kBatch];
    Footprint fp[kBatch];
    simd::for_chunks<kBatch>(n, [&](int base, int m, int m8) {
        for (int k = 0; k < m8; ++k) {
            const glm::vec3& d = dirs[base + std::min(k, m - 1)];
            dx[k] = d.x; dy[k] = d.y; dz[k] = d.z;
        }
        locate_lanes(m8, dx, dy, dz, texel, inv, fp);
        for (int k = 0; k < m; ++k) prefetch(fp[k]);
        for (int k = 0; k < m; ++k) {
            pdf[base + k] = texel_pdf(texels_[size_t(texel[k])]) * (inv[k] * inv[k] * inv[k]);
            L[base + k] = radiance_at(fp[k]);
        }
    });
}

}  // namespace snowfx::render
