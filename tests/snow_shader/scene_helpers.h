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

}  // namespace snowfx::test
