#include "render/camera/camera.h"

#include "render/perf/simd8.h"
#include "snowfx/common/constants.h"

#include <cmath>
#include <stdexcept>

namespace snowfx::render {

Camera::Camera(const CameraDesc& d, int width, int height) {
    if (d.type == "orthographic") projection_ = Projection::Orthographic;
    else if (d.type == "environment") projection_ = Projection::Environment;
    else if (d.type != "pinhole" && d.type != "thin_lens")
        throw std::invalid_argument("unknown camera type '" + d.type +
                                    "' (expected pinhole, thin_lens, orthographic or environment)");
    origin_ = glm::vec3(d.position);
    forward_ = glm::normalize(glm::vec3(d.look_at - d.position));
    right_ = glm::normalize(glm::cross(forward_, glm::vec3(d.up)));
    up_ = glm::cross(right_, forward_);
    const float w = float(width), h = float(height), aspect = w / h;
    // Half extents of the image plane: at distance 1 (perspective), in metres
    // (orthographic), or the angles: azimuth ±π, polar angle 0..π (environment).
    float half_x = 0, half_y = 0;
    switch (projection_) {
    case Projection::Perspective:
        half_y = std::tan(float(d.fov) * 0.5f);
        half_x = half_y * aspect;
        break;
    case Projection::Orthographic:
        half_y = float(d.view_height) * 0.5f;
        half_x = half_y * aspect;
        break;
    case Projection::Environment:
        half_x = float(common::kPi);
        half_y = -float(common::kPi) * 0.5f;  // sy = π y / height: row 0 looks at `up`
        break;
    }
    sx_scale_ = 2 * half_x / w;
    sx_offset_ = -half_x;
    sy_scale_ = -2 * half_y / h;
    sy_offset_ = half_y;
    if (projection_ == Projection::Environment) sy_offset_ = 0;
    aperture_ = d.type == "thin_lens" ? float(d.aperture) : 0.0f;
    focus_ = d.focus_distance > 0 ? float(d.focus_distance) : float(glm::length(d.look_at - d.position));
    shutter_ = float(d.shutter_close - d.shutter_open);
}

// generate()'s pinhole branch for eight rays at a time (pinhole_dir over f8).
void Camera::generate_many(int n, const float* film_x, const float* film_y, const float* time_u, Ray* out) const {
    const float tmax = Ray().tmax;
    for (int k = 0; k < n; k += 8) {
        simd::f8 nx, ny, nz;
        pinhole_dir(simd::load(film_x + k), simd::load(film_y + k), &nx, &ny, &nz);
        for (int l = 0; l < 8; ++l) {
            Ray& r = out[k + l];
            r.o = origin_;
            r.d = {nx[l], ny[l], nz[l]};
            r.tmax = tmax;
            r.time = shutter_ > 0 ? time_u[k + l] : 0.0f;
        }
    }
}

}  // namespace snowfx::render
