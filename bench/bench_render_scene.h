// The throughput benchmark's scene, shared by bench_render*.cpp: the
// Stanford Dragon (fetched asset, scaled to 1 m, flat shaded) on a 100 m
// ground plane, coated-diffuse dragon, diffuse ground, sun (35°, az 60°) +
// Preetham sky, max depth 8.
#pragma once

#include "harness/harness.h"

#include "render/api.h"
#include "scene/mesh_io.h"
#include "scene/param_reader.h"
#include "snowfx/common/constants.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace snowfx::bench {


inline std::shared_ptr<TriangleMesh> ground(float half) {
    auto m = std::make_shared<TriangleMesh>();
    m->positions = {{-half, 0, -half}, {half, 0, -half}, {half, 0, half}, {-half, 0, half}};
    m->indices = {0, 2, 1, 0, 3, 2};
    return m;
}

inline TextureDesc constant_texture(glm::dvec3 v) {
    TextureDesc t;
    t.value = v;
    return t;
}

inline ParamSet defaults_of(const ParamTable* t) { return default_params(*t); }

struct Bench {
    Scene scene;
    FrameGeometry geo;
};

inline void setup(Bench& b, std::shared_ptr<TriangleMesh> dragon, int w, int h) {
    b.scene.path = "bench.json";
    b.scene.render.width = w;
    b.scene.render.height = h;
    b.scene.render.max_depth = 8;
    b.scene.camera.position = {0.2, 0.55, 1.6};
    b.scene.camera.look_at = {0, 0.3, 0};
    b.scene.camera.fov = 40 * snowfx::common::kPi / 180;
    MaterialDesc md{"dragon", "coated_diffuse", defaults_of(render::material_params("coated_diffuse"))};
    md.params.set("color", constant_texture(glm::dvec3(0.65, 0.55, 0.4)));
    md.params.set("roughness", 0.3);
    MaterialDesc mg{"ground", "diffuse", defaults_of(render::material_params("diffuse"))};
    mg.params.set("color", constant_texture(glm::dvec3(0.35)));
    b.scene.materials = {md, mg};
    MeshObject d;
    d.name = "dragon";
    d.mesh = dragon;
    d.material = "dragon";
    d.object_id = 1;
    MeshObject g;
    g.name = "ground";
    g.mesh = ground(50);
    g.material = "ground";
    g.object_id = 2;
    b.geo.meshes = {d, g};
}

inline void sun_and_sky(Scene& s) {
    LightDesc sun{"sun", defaults_of(render::light_params("sun"))};
    sun.params.set("elevation", 35.0);
    sun.params.set("azimuth", 60.0);
    LightDesc sky{"sky", defaults_of(render::light_params("sky"))};
    sky.params.set("model", std::string("preetham"));
    sky.params.set("ground", glm::dvec3(0.02));
    s.lights = {sun, sky};
}

// The dragon scaled to 1 m long, standing on y = 0, without vertex normals;
// throws Error naming the file when the asset is missing.
inline std::shared_ptr<TriangleMesh> load_dragon() {
    const std::string path = std::string(SNOWFX_ASSETS_DIR) + "/stanford-dragon/dragon_vrip.ply";
    if (!std::filesystem::exists(path)) throw Error(path + " is missing: run scripts/fetch-assets.sh");
    const auto t0 = Clock::now();
    auto dragon = std::make_shared<TriangleMesh>(read_mesh(path));
    std::printf("dragon: %zu triangles, loaded in %.2f s\n", dragon->triangle_count(), seconds_since(t0));
    // Scale to 1 m long, standing on y = 0.
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (auto& p : dragon->positions) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    const float s = 1.0f / (hi.x - lo.x);
    for (auto& p : dragon->positions) p = (p - glm::vec3(0.5f * (lo.x + hi.x), lo.y, 0.5f * (lo.z + hi.z))) * s;
    dragon->normals.clear();

    return dragon;
}

}  // namespace snowfx::bench
