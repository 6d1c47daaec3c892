// Cameras: pinhole and thin lens (aperture = lens radius in metres, focus
// distance; 0 = distance to look_at). Vertical field of view. Each ray gets
// a time in [0, 1] over the shutter interval (Embree motion time).
#pragma once

#include "render/hit.h"
#include "scene/scene.h"

namespace snowfx::render {

class Camera {
public:
    Camera(const CameraDesc& desc, int width, int height);
    // film: continuous pixel coordinates (0,0 = top-left corner); lens, time: uniform numbers.
    Ray generate(glm::vec2 film, glm::vec2 lens, float time_u) const;
    bool has_motion() const { return shutter_ > 0; }
    // generate() reads `lens` only for a thin lens, `time_u` only with a shutter interval.
    bool has_lens() const { return aperture_ > 0; }
    glm::vec3 forward() const { return forward_; }

private:
    glm::vec3 origin_, forward_, right_, up_;
    float tan_half_, aspect_, aperture_, focus_;
    float width_, height_;
    float shutter_;
};

}  // namespace snowfx::render
