// Helpers for renderer tests: small scenes built in code, image statistics
// from the film's per-pixel mean, variance of the mean and sample count.
#pragma once

#include "render/api.h"
#include "scene/param_reader.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cstring>

#include <cmath>
#include <memory>
#include <string>

namespace snowfx::test {

inline TextureDesc constant_texture(glm::dvec3 v) {
    TextureDesc t;
    t.value = v;
    return t;
}

inline std::shared_ptr<TriangleMesh> quad(float half, bool facing_up = true) {
    auto m = std::make_shared<TriangleMesh>();
    m->name = "quad";
    m->positions = {{-half, 0, -half}, {half, 0, -half}, {half, 0, half}, {-half, 0, half}};
    if (facing_up) m->indices = {0, 2, 1, 0, 3, 2};
    else m->indices = {0, 1, 2, 0, 2, 3};
    return m;
}

// UV sphere of radius r at the origin; inward = normals (winding) pointing inside.
inline std::shared_ptr<TriangleMesh> uv_sphere(float r, int seg, bool inward = false) {
    auto m = std::make_shared<TriangleMesh>();
    m->name = "sphere";
    const int rings = seg / 2;
    for (int j = 0; j <= rings; ++j)
        for (int i = 0; i <= seg; ++i) {
            const float th = snowfx::common::kPiF * j / rings, ph = 2 * snowfx::common::kPiF * i / seg;
            m->positions.push_back(r * glm::vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
        }
    auto id = [&](int i, int j) { return uint32_t(j * (seg + 1) + i); };
    for (int j = 0; j < rings; ++j)
        for (int i = 0; i < seg; ++i) {
            uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
            // outward winding: (a, b, c) has normal pointing out for this parametrisation?
            uint32_t t1[3] = {a, b, c}, t2[3] = {a, c, d};
            glm::vec3 n = glm::cross(m->positions[b] - m->positions[a], m->positions[c] - m->positions[a]);
            glm::vec3 n2 = glm::cross(m->positions[c] - m->positions[a], m->positions[d] - m->positions[a]);
            const glm::vec3 centre = m->positions[a] + m->positions[c];
            const bool out1 = glm::dot(n, centre) > 0 || glm::dot(n2, centre) > 0;
            if (out1 == inward) { std::swap(t1[1], t1[2]); std::swap(t2[1], t2[2]); }
            for (uint32_t k : t1) m->indices.push_back(k);
            for (uint32_t k : t2) m->indices.push_back(k);
        }
    // Drop degenerate triangles at the poles.
    std::vector<uint32_t> idx;
    for (size_t t = 0; t < m->indices.size(); t += 3) {
        const glm::vec3 p0 = m->positions[m->indices[t]], p1 = m->positions[m->indices[t + 1]],
                        p2 = m->positions[m->indices[t + 2]];
        if (glm::length(glm::cross(p1 - p0, p2 - p0)) > 1e-9f)
            idx.insert(idx.end(), m->indices.begin() + t, m->indices.begin() + t + 3);
    }
    m->indices = idx;
    return m;
}

struct TestScene {
    Scene scene;
    FrameGeometry geometry;
    TestScene(int w, int h) {
        scene.path = std::string(SNOWFX_TEST_TMP) + "/scene.json";
        scene.render.width = w;
        scene.render.height = h;
        scene.render.max_depth = 16;
        scene.render.filter = "box";
        scene.render.filter_radius = 0.5;
        // Per-pixel checks ("every pixel within 4 SE") need a variance with
        // many degrees of freedom: one replica stores s^2/n (spp - 1 dof, an
        // upper bound for these stratified samples). The replica estimate
        // (default 2: honest but 1 dof per pixel) is tested where it matters,
        // test_variance_honesty.cpp.
        scene.render.replicas = 1;
    }
    ParamSet& material(const std::string& name, const std::string& type) {
        MaterialDesc m;
        m.name = name;
        m.type = type;
        m.params = default_params(*render::material_params(type));
        scene.materials.push_back(m);
        return scene.materials.back().params;
    }
    ParamSet& light(const std::string& type) {
        LightDesc l;
        l.type = type;
        l.params = default_params(*render::light_params(type));
        scene.lights.push_back(l);
        return scene.lights.back().params;
    }
    void mesh(std::shared_ptr<TriangleMesh> m, const std::string& material, glm::mat4 xf = glm::mat4(1), uint32_t id = 1) {
        MeshObject o;
        o.name = "obj" + std::to_string(geometry.meshes.size());
        o.mesh = m;
        o.material = material;
        o.placement.xf = xf;
        o.object_id = id;
        geometry.meshes.push_back(o);
    }
    render::Film render(int spp, uint64_t seed = 1, int threads = 0) const {
        render::FrameJob job;
        job.scene = &scene;
        job.geometry = &geometry;
        job.camera = scene.camera;
        job.spp = spp;
        job.seed = seed;
        job.threads = threads;
        return render::render_frame(job);
    }
};

// Camera 2 m above a large Lambertian plane of `albedo`, looking straight
// down (no lights: the test adds them).
inline TestScene plane_scene(double albedo) {
    TestScene t(32, 32);
    t.scene.camera.position = {0, 2, 0};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.up = {0, 0, -1};
    t.scene.camera.fov = 0.5;
    t.material("ground", "diffuse").set("color", constant_texture(glm::dvec3(albedo)));
    t.mesh(quad(1000), "ground");
    return t;
}

// White furnace: an albedo-1 Lambertian unit sphere under a uniform sky of
// radiance 1, seen from 3 m (every pixel renders 1).
inline TestScene furnace_sphere_under_sky(int size) {
    TestScene t(size, size);
    t.scene.camera.position = {0, 0, 3};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.fov = 0.5;
    t.scene.render.max_depth = 64;
    t.material("white", "diffuse").set("color", constant_texture(glm::dvec3(1)));
    t.mesh(uv_sphere(1, 48), "white");
    t.light("sky");  // constant radiance 1
    return t;
}

// White furnace: the camera inside a closed unit sphere of Kd = 0.5 and
// emission 0.5: L = 0.5 + 0.5 L, so L = 1.
inline TestScene furnace_inside_emissive_sphere(int size) {
    TestScene t(size, size);
    t.scene.camera.position = {0, 0, 0.3};
    t.scene.camera.look_at = {0, 0, 0};
    t.scene.camera.fov = 1.2;
    t.scene.render.max_depth = 100;
    ParamSet& m = t.material("wall", "diffuse");
    m.set("color", constant_texture(glm::dvec3(0.5)));
    m.set("emission", glm::dvec3(0.5));
    t.mesh(uv_sphere(1, 48, /*inward=*/true), "wall");
    return t;
}

inline const std::vector<float>& layer(const render::Film& f, const std::string& n) { return f.layers.at(n).data; }

// Mean over pixels (channel c) of a film's beauty and its standard error,
// from the per-pixel variance of the mean (pixels are independent).
struct ImageStat { double mean = 0, se = 0; size_t n = 0; };
inline ImageStat image_stat(const render::Film& f, int c) {
    const auto& b = layer(f, "beauty");
    const auto& v = layer(f, "variance");
    ImageStat s;
    double var = 0;
    for (size_t p = 0; p < size_t(f.width) * f.height; ++p) {
        s.mean += b[3 * p + c];
        var += v[3 * p + c];
        ++s.n;
    }
    s.mean /= s.n;
    s.se = std::sqrt(var) / s.n;
    return s;
}

// Fraction of pixels whose mean is within k standard errors of `expected`.
inline double fraction_within(const render::Film& f, int c, double expected, double k) {
    const auto& b = layer(f, "beauty");
    const auto& v = layer(f, "variance");
    size_t ok = 0, n = size_t(f.width) * f.height;
    for (size_t p = 0; p < n; ++p)
        if (std::abs(b[3 * p + c] - expected) <= k * std::sqrt(v[3 * p + c]) + 1e-6) ++ok;
    return double(ok) / n;
}

}  // namespace snowfx::test
