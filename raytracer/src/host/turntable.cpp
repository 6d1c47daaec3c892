#include "host/turntable.h"

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <cmath>

namespace snowfx::host {

double turntable_angle(const TurntableDesc& t, int frame_start, int frame, double fraction) {
    if (!t.enabled) return 0.0;
    long long k = (static_cast<long long>(frame) - frame_start) % t.frames;
    if (k < 0) k += t.frames;
    double phase = (double(k) + fraction) / double(t.frames);  // [0, 1) per cycle
    double turns = t.degrees_per_cycle / (2 * glm::pi<double>());
    if (std::fabs(turns - std::round(turns)) < 1e-9) return t.degrees_per_cycle * phase;
    return 0.5 * t.degrees_per_cycle * std::sin(2 * glm::pi<double>() * phase);
}

glm::dmat4 turntable_rotation(const TurntableDesc& t, double angle) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), t.pivot);
    m = glm::rotate(m, angle, t.axis);
    return glm::translate(m, -t.pivot);
}

CameraDesc turntable_camera(const Scene& scene, int frame) {
    CameraDesc c = scene.camera;
    const TurntableDesc& t = scene.turntable;
    if (!t.enabled || t.target != "camera") return c;
    double a = turntable_angle(t, scene.render.frame_start, frame);
    glm::dmat4 r = turntable_rotation(t, a);
    c.position = glm::dvec3(r * glm::dvec4(c.position, 1.0));
    c.look_at = glm::dvec3(r * glm::dvec4(c.look_at, 1.0));
    c.up = glm::dvec3(r * glm::dvec4(c.up, 0.0));
    return c;
}

}  // namespace snowfx::host
