#include "render/camera.h"

#include "render/sampling.h"

#include <cmath>
#include <stdexcept>

namespace snowfx::render {

Camera::Camera(const CameraDesc& d, int width, int height) {
    if (d.type != "pinhole" && d.type != "thin_lens")
        throw std::invalid_argument("unknown camera type '" + d.type + "' (expected pinhole or thin_lens)");
    origin_ = glm::vec3(d.position);
    forward_ = glm::normalize(glm::vec3(d.look_at - d.position));
    right_ = glm::normalize(glm::cross(forward_, glm::vec3(d.up)));
    up_ = glm::cross(right_, forward_);
    tan_half_ = std::tan(float(d.fov) * 0.5f);
    width_ = float(width);
    height_ = float(height);
    aspect_ = width_ / height_;
    aperture_ = d.type == "thin_lens" ? float(d.aperture) : 0.0f;
    focus_ = d.focus_distance > 0 ? float(d.focus_distance) : float(glm::length(d.look_at - d.position));
    shutter_ = float(d.shutter_close - d.shutter_open);
}

Ray Camera::generate(glm::vec2 film, glm::vec2 lens, float time_u) const {
    const float sx = (2 * film.x / width_ - 1) * tan_half_ * aspect_;
    const float sy = (1 - 2 * film.y / height_) * tan_half_;
    glm::vec3 dir = glm::normalize(forward_ + sx * right_ + sy * up_);
    Ray r;
    r.o = origin_;
    if (aperture_ > 0) {
        const glm::vec3 focus_point = origin_ + dir * (focus_ / glm::dot(dir, forward_));
        const glm::vec2 l = aperture_ * sample_concentric_disk(lens);
        r.o = origin_ + l.x * right_ + l.y * up_;
        dir = glm::normalize(focus_point - r.o);
    }
    r.d = dir;
    r.time = shutter_ > 0 ? time_u : 0.0f;
    return r;
}

}  // namespace snowfx::render
