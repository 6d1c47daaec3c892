// Shared by the instancing tests: test meshes, random instance sets, and the
// image statistics (region means with their standard errors from the film's
// per-pixel variance) that instanced and flattened renders are compared with.
#pragma once

#include "render/api.h"
#include "scene/param_reader.h"
#include "snowfx/common/constants.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx::instancing_test {

// Closed unit icosphere (radius 1) subdivided `levels` times: 20·4^levels triangles.
inline std::shared_ptr<TriangleMesh> icosphere(int levels) {
    auto m = std::make_shared<TriangleMesh>();
    const float t = (1 + std::sqrt(5.0f)) / 2;
    m->positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    m->indices = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
                  3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (int l = 0; l < levels; ++l) {
        std::vector<uint32_t> next;
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            m->positions.push_back(0.5f * (m->positions[a] + m->positions[b]));
            return mid[key] = uint32_t(m->positions.size() - 1);
        };
        for (size_t i = 0; i < m->indices.size(); i += 3) {
            const uint32_t a = m->indices[i], b = m->indices[i + 1], c = m->indices[i + 2];
            const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        m->indices = std::move(next);
    }
    for (auto& p : m->positions) p = glm::normalize(p);
    return m;
}

// Closed hexagonal plate (a flake-like prism), diameter 2, thickness 0.3.
inline std::shared_ptr<TriangleMesh> hex_plate() {
    auto m = std::make_shared<TriangleMesh>();
    for (float y : {-0.15f, 0.15f}) {
        m->positions.push_back({0, y, 0});
        for (int k = 0; k < 6; ++k) {
            const float a = float(k) * snowfx::common::kPiF / 3;
            m->positions.push_back({std::cos(a), y, std::sin(a)});
        }
    }
    for (int k = 0; k < 6; ++k) {
        const uint32_t a = 1 + k, b = 1 + (k + 1) % 6;
        m->indices.insert(m->indices.end(), {0, b, a, 7, 7 + a, 7 + b, a, b, 7 + b, a, 7 + b, 7 + a});
    }
    return m;
}

// `count` instances, random rotation, scale 0.05–0.12 m, in a 1.6×1×0.8 m box at the origin.
inline InstanceSet random_instances(std::vector<std::shared_ptr<TriangleMesh>> protos, size_t count, uint32_t steps,
                             uint64_t seed) {
    InstanceSet is;
    is.name = "flakes";
    is.object_id = 1;
    for (auto& p : protos) is.prototypes.push_back({p, ""});
    is.motion_steps = steps;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    for (size_t i = 0; i < count; ++i) {
        is.prototype_ids.push_back(uint32_t(rng() % protos.size()));
        const glm::vec3 c((u(rng) - 0.5f) * 1.6f, (u(rng) - 0.5f) * 1.0f, (u(rng) - 0.5f) * 0.8f);
        const glm::vec3 axis = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f) + 1e-3f);
        const float angle = 6.2831853f * u(rng), scale = 0.05f + 0.07f * u(rng);
        for (uint32_t s = 0; s < steps; ++s) {
            const glm::vec3 fall(0, -0.02f * float(s), 0);  // 2 cm over the shutter
            glm::mat4 xf = glm::translate(glm::mat4(1), c + fall);
            xf = glm::rotate(xf, angle + 0.3f * float(s), axis);
            is.transforms.push_back(glm::scale(xf, glm::vec3(scale)));
        }
    }
    return is;
}

inline Scene test_scene(int w, int h) {
    Scene s;
    s.render.width = w;
    s.render.height = h;
    s.camera.position = {0, 0.3, 2.2};
    s.camera.look_at = {0, 0, 0};
    const ParamTable* sun = render::light_params("sun");
    if (!sun) throw std::runtime_error("renderer has no 'sun' light");
    s.lights.push_back({"sun", default_params(*sun)});
    return s;
}

struct Stat { double mean = 0, var_of_mean = 0; };

// Mean of channel `c` over a pixel rectangle and its variance from the film's per-pixel
// variance of the mean (pixels are independent: each sample lands in one pixel).
inline Stat region(const render::Film& f, int c, int x0, int y0, int x1, int y1) {
    const auto& b = f.layers.at("beauty").data;
    const auto& v = f.layers.at("variance").data;
    Stat s;
    double n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const size_t p = size_t(y) * f.width + x;
            s.mean += b[3 * p + c];
            s.var_of_mean += v[3 * p + c];
            n += 1;
        }
    s.mean /= n;
    s.var_of_mean /= n * n;
    return s;
}

inline double z_score(const Stat& a, const Stat& b) {
    return (a.mean - b.mean) / std::sqrt(a.var_of_mean + b.var_of_mean);
}

inline render::Film render_film(const Scene& s, const FrameGeometry& g, uint64_t seed, int spp) {
    render::FrameJob job;
    job.scene = &s;
    job.geometry = &g;
    job.camera = s.camera;
    job.spp = spp;
    job.seed = seed;
    return render::render_frame(job);
}

// Largest |z| over the whole-image means of R,G,B and the 4×4 regions' means of G.
inline double max_abs_z(const render::Film& a, const render::Film& b) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(z_score(region(a, c, 0, 0, a.width, a.height),
                                                                             region(b, c, 0, 0, b.width, b.height))));
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const int x0 = i * a.width / 4, x1 = (i + 1) * a.width / 4, y0 = j * a.height / 4, y1 = (j + 1) * a.height / 4;
            worst = std::max(worst, std::abs(z_score(region(a, 1, x0, y0, x1, y1), region(b, 1, x0, y0, x1, y1))));
        }
    return worst;
}

}  // namespace snowfx::instancing_test
