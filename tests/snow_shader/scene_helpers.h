// Small scene-building helpers the snow-shader image tests share: a
// material parameter set as a scene file would set it (so the material's
// "explicitly set" checks see it), and a box primitive as a mesh.
#pragma once

#include "render/render_fixture.h"
#include "scene/primitives.h"

#include <memory>
#include <string>
#include <utility>

namespace snowfx::test {

// p[name] = v, marked as given explicitly (as parsing a scene marks it).
inline void set(ParamSet& p, const std::string& name, ParamSet::Value v) {
    p.set(name, std::move(v));
    p.explicit_names.push_back(name);
}

// The `box` primitive of the given size (m), centred on the origin.
inline std::shared_ptr<TriangleMesh> box(glm::dvec3 size) {
    ParamSet p = default_params(*primitive_params("box"));
    p.set("size", size);
    return std::make_shared<TriangleMesh>(make_primitive("box", p));
}

// Points the test camera, set up facing +y, through the rigid placement
// `place`: position and look-at are placed as points, up as a direction.
inline void place_camera(TestScene& t, const glm::mat4& place, glm::vec3 position, glm::vec3 look_at, glm::vec3 up,
                         double fov) {
    auto at = [&](glm::vec3 v) { return glm::dvec3(glm::vec3(place * glm::vec4(v, 1))); };
    t.scene.camera.position = at(position);
    t.scene.camera.look_at = at(look_at);
    t.scene.camera.up = glm::dvec3(glm::vec3(place * glm::vec4(up, 0)));
    t.scene.camera.fov = fov;
}

}  // namespace snowfx::test
