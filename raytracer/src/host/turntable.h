// Per-frame turntable motion. A cycle of `frames` frames turns by the
// scene's degrees: a multiple of 360 orbits continuously; any other amount
// swings back and forth (-deg/2 .. +deg/2, sinusoidally) so the loop is
// still seamless. Frame N + frames gives exactly the transform of frame N:
// the phase is reduced modulo `frames` in integers before any float maths.
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>

namespace snowfx::host {

// Rotation angle (radians) at `frame` + `fraction` (0..1 within the frame).
double turntable_angle(const TurntableDesc& t, int frame_start, int frame, double fraction = 0.0);

// Rotation about the turntable axis through the pivot.
glm::dmat4 turntable_rotation(const TurntableDesc& t, double angle);

// This frame's camera: orbited when the turntable targets the camera.
CameraDesc turntable_camera(const Scene& scene, int frame);

}  // namespace snowfx::host
