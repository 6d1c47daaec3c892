// Cameras (scene "camera" object):
//   type          pinhole | thin_lens | orthographic | environment   default pinhole
//   position, look_at, up                                            the camera frame
//   fov           vertical field of view, degrees (pinhole, thin_lens) default 40
//   aperture      lens radius, m (thin_lens, > 0)
//   focus_distance m; 0 = distance to look_at (thin_lens)
//   view_height   height of the view, m (orthographic)               default 2
//   shutter       [open, close], fractions of a frame                default [0, 0]
// Orthographic rays are parallel to the viewing direction and start on the
// plane through `position` (analytic image tests want areas, not angles).
// The environment camera sees the whole sphere in latitude-longitude:
// column u = x / width is the azimuth, 2π(u - ½) from the viewing direction
// towards `right`, row v = y / height the polar angle πv from `up`; the image
// centre looks along the viewing direction. Each ray gets a time in [0, 1]
// over the shutter interval (Embree motion time).
#pragma once

#include "render/geometry/hit.h"
#include "render/perf/simd8.h"
#include "render/sampling/sampling.h"
#include "scene/scene.h"

#include <cmath>

namespace snowfx::render {

class Camera {
public:
    enum class Projection { Perspective, Orthographic, Environment };

    Camera(const CameraDesc& desc, int width, int height);
    // film: continuous pixel coordinates (0,0 = top-left corner); lens, time: uniform numbers.
    // Inline: called per camera sample, its ray is then written straight into
    // the caller's array (out of line it went through a stack copy whose
    // reload stalled on store forwarding, ~0.5 % of a render).
    Ray generate(glm::vec2 film, glm::vec2 lens, float time_u) const;
    // generate() of n film points at once, n a multiple of 8, for a pinhole
    // (perspective without a lens: batches_rays()): eight rays at a time in
    // SIMD, the square root and divide of each normalisation eight-wide
    // instead of one long latency chain per ray. Both run pinhole_dir(), so
    // every ray is generate()'s bit for bit (CameraBatch tests). time_u: per
    // ray, read only with a shutter interval.
    bool batches_rays() const { return projection_ == Projection::Perspective && aperture_ <= 0; }
    void generate_many(int n, const float* film_x, const float* film_y, const float* time_u, Ray* out) const;
    bool has_motion() const { return shutter_ > 0; }
    // generate() reads `lens` only for a thin lens, `time_u` only with a shutter interval.
    bool has_lens() const { return aperture_ > 0; }
    glm::vec3 forward() const { return forward_; }
    Projection projection() const { return projection_; }
    // Angle (rad) one pixel subtends at the image centre: the spread of a
    // pixel's ray cone (its width at distance t is about t times this); 0
    // for the orthographic camera (parallel rays: no cone to track).
    float pixel_spread() const { return projection_ == Projection::Orthographic ? 0.0f : std::abs(sy_scale_); }

private:
    // The unit direction of a perspective ray through film point (X, Y),
    // written once over F (float, or simd::f8 for eight rays): sx = X·sx_scale
    // + sx_offset, d = sy·up + (sx·right + forward), d · (1 / sqrt(d·d)), every
    // product that feeds a sum one fused multiply-add (the contractions GCC
    // had chosen for the scalar code, so images did not change; left to the
    // compiler, copies inlined in different places could round differently).
    template <class F>
    void pinhole_dir(F X, F Y, F* dx, F* dy, F* dz) const {
        using simd::broadcast;
        using simd::fmadd;
        const F sx = fmadd(X, broadcast<F>(sx_scale_), broadcast<F>(sx_offset_));
        const F sy = fmadd(Y, broadcast<F>(sy_scale_), broadcast<F>(sy_offset_));
        const F x = fmadd(sy, broadcast<F>(up_.x), fmadd(sx, broadcast<F>(right_.x), broadcast<F>(forward_.x)));
        const F y = fmadd(sy, broadcast<F>(up_.y), fmadd(sx, broadcast<F>(right_.y), broadcast<F>(forward_.y)));
        const F z = fmadd(sy, broadcast<F>(up_.z), fmadd(sx, broadcast<F>(right_.z), broadcast<F>(forward_.z)));
        const F inv = 1.0f / simd::sqrt(simd::dot3(x, y, z, x, y, z));
        *dx = x * inv;
        *dy = y * inv;
        *dz = z * inv;
    }

    Projection projection_ = Projection::Perspective;
    glm::vec3 origin_, forward_, right_, up_;
    float aperture_, focus_;
    // film -> image plane at distance 1 (perspective) or the view plane in metres (orthographic)
    float sx_scale_, sx_offset_, sy_scale_, sy_offset_;
    float shutter_;
};

inline Ray Camera::generate(glm::vec2 film, glm::vec2 lens, float time_u) const {
    Ray r;
    r.time = shutter_ > 0 ? time_u : 0.0f;
    // (2 x / width - 1) tan(fov/2) aspect and (1 - 2 y / height) tan(fov/2),
    // as multiply-adds: two divides per camera ray were on its latency chain.
    const float sx = film.x * sx_scale_ + sx_offset_;
    const float sy = film.y * sy_scale_ + sy_offset_;
    if (projection_ == Projection::Orthographic) {
        r.o = origin_ + sx * right_ + sy * up_;
        r.d = forward_;
        return r;
    }
    if (projection_ == Projection::Environment) {
        // Here sx = azimuth from forward towards right, sy = polar angle from up.
        const float st = std::sin(sy), ct = std::cos(sy);
        r.o = origin_;
        r.d = glm::normalize(st * (std::sin(sx) * right_ + std::cos(sx) * forward_) + ct * up_);
        return r;
    }
    glm::vec3 dir;
    pinhole_dir(film.x, film.y, &dir.x, &dir.y, &dir.z);
    r.o = origin_;
    if (aperture_ > 0) {
        const glm::vec3 focus_point = origin_ + dir * (focus_ / glm::dot(dir, forward_));
        const glm::vec2 l = aperture_ * sample_concentric_disk(lens);
        r.o = origin_ + l.x * right_ + l.y * up_;
        dir = glm::normalize(focus_point - r.o);
    }
    r.d = dir;
    return r;
}

}  // namespace snowfx::render
