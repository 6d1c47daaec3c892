// The overhang shapes of the blocked-sky tests (test_fall.cpp,
// test_blocked_sky.cpp), each standing on a ground that is a target too:
//   mushroom  one closed mesh: a steep conical cap (60 deg, past the 50 deg
//             repose) over a stem that flares into an upward-facing flange
//             under the cap;
//   table     a flat table top under a steep gable roof on four posts;
//   coil      a tube wound in a helix whose turns shelter the ones below.
#pragma once

#include "cover_scenes.h"
#include "snowfx/common/constants.h"

#include <string>
#include <vector>

namespace snowfx::test {

// Orients a closed mesh outward (by its signed volume).
inline InputMesh outward(InputMesh m, const char* name, uint32_t id) {
    double vol = 0;
    for (size_t f = 0; f + 2 < m.indices.size(); f += 3) {
        const glm::dvec3 a = m.positions[m.indices[f]], b = m.positions[m.indices[f + 1]], c = m.positions[m.indices[f + 2]];
        vol += glm::dot(a, glm::cross(b, c)) / 6;
    }
    if (vol < 0)
        for (size_t f = 0; f + 2 < m.indices.size(); f += 3) std::swap(m.indices[f + 1], m.indices[f + 2]);
    return finish(std::move(m), name, id);
}

// A closed surface of revolution about the y axis through (cx, cz): the
// profile (r, y) runs from the axis at the bottom to the axis at the top.
inline InputMesh revolve(const std::vector<glm::dvec2>& profile, int segments, glm::dvec2 centre, const char* name, uint32_t id) {
    InputMesh m;
    std::vector<std::vector<uint32_t>> ring(profile.size());
    for (size_t k = 0; k < profile.size(); ++k) {
        const int n = profile[k].x > 0 ? segments : 1;
        for (int j = 0; j < n; ++j) {
            const double a = 2 * snowfx::common::kPi * j / segments;
            ring[k].push_back(uint32_t(m.positions.size()));
            m.positions.push_back({float(centre.x + profile[k].x * std::cos(a)), float(profile[k].y),
                                   float(centre.y + profile[k].x * std::sin(a))});
        }
    }
    for (size_t k = 0; k + 1 < profile.size(); ++k)
        for (int j = 0; j < segments; ++j) {
            auto at = [&](size_t r, int i) { return ring[r].size() == 1 ? ring[r][0] : ring[r][size_t(i % segments)]; };
            const uint32_t a = at(k, j), b = at(k, j + 1), c = at(k + 1, j), d = at(k + 1, j + 1);
            if (a != b) m.indices.insert(m.indices.end(), {a, b, c});
            if (c != d) m.indices.insert(m.indices.end(), {b, d, c});
        }
    return outward(std::move(m), name, id);
}

// A tube of radius a along a helix of radius R and pitch P (turns), ends capped.
inline InputMesh coil(double R, double a, double P, double turns, double y0) {
    InputMesh m;
    const int along = int(48 * turns), around = 16;
    for (int i = 0; i <= along; ++i) {
        const double t = turns * 2 * snowfx::common::kPi * i / along;
        const glm::dvec3 c(R * std::cos(t), y0 + P * t / (2 * snowfx::common::kPi), R * std::sin(t));
        const glm::dvec3 tangent = glm::normalize(glm::dvec3(-R * std::sin(t), P / (2 * snowfx::common::kPi), R * std::cos(t)));
        const glm::dvec3 radial(std::cos(t), 0, std::sin(t));
        const glm::dvec3 up = glm::normalize(glm::cross(tangent, radial));
        const glm::dvec3 side = glm::cross(up, tangent);
        for (int j = 0; j < around; ++j) {
            const double b = 2 * snowfx::common::kPi * j / around;
            m.positions.push_back(glm::vec3(c + a * (std::cos(b) * side + std::sin(b) * up)));
        }
    }
    for (int i = 0; i < along; ++i)
        for (int j = 0; j < around; ++j) {
            const uint32_t p = uint32_t(i * around + j), q = uint32_t(i * around + (j + 1) % around);
            m.indices.insert(m.indices.end(), {p, q, p + around, q, q + around, p + around});
        }
    for (int end : {0, along}) {  // caps: fans to the centre of the end ring
        glm::vec3 c(0);
        for (int j = 0; j < around; ++j) c += m.positions[size_t(end * around + j)] / float(around);
        const uint32_t ci = uint32_t(m.positions.size());
        m.positions.push_back(c);
        for (int j = 0; j < around; ++j) {
            const uint32_t p = uint32_t(end * around + j), q = uint32_t(end * around + (j + 1) % around);
            if (end == 0) m.indices.insert(m.indices.end(), {ci, q, p});
            else m.indices.insert(m.indices.end(), {ci, p, q});
        }
    }
    return outward(std::move(m), "coil", 2);
}

// The three overhang scenes, at an arbitrary place in the world (the code
// must not care where), each on a target ground.
struct Shape {
    const char* name;
    std::vector<InputMesh> meshes;
};

// `yaw` (radians) turns each scene about the vertical through its origin
// before it is moved to `at` (gravity is along -y; any turn about it is a
// valid orientation of the same scene).
inline std::vector<Shape> overhang_shapes(glm::vec3 at, double yaw = 0) {
    std::vector<Shape> out;
    auto shift = [&](std::vector<InputMesh> s) {
        for (auto& m : s) {
            const float c = float(std::cos(yaw)), s = float(std::sin(yaw));
            for (auto& p : m.positions) p = glm::vec3(c * p.x - s * p.z, p.y, s * p.x + c * p.z) + at;
            m.normals = plugin::core::vertex_normals(m.positions, m.indices);
        }
        return s;
    };
    const double cone = std::tan(60 * snowfx::common::kPi / 180.0);
    out.push_back({"mushroom", shift({plane(3, 6), revolve({{0, 0}, {0.35, 0}, {0.35, 0.05}, {0.1, 0.05}, {0.1, 0.6},
                                                             {0.6, 0.6}, {0.6, 0.66}, {0, 0.66 + 0.6 * cone}},
                                                            48, {0, 0}, "mushroom", 2)})});
    // Gable roof: a closed triangular prism, 60-degree faces, eaves at 1.0 m.
    InputMesh roof;
    const float h = float(0.5 * cone);
    roof.positions = {{-0.5f, 1.0f, -0.6f}, {0.5f, 1.0f, -0.6f}, {0, 1.0f + h, -0.6f},
                      {-0.5f, 1.0f, 0.6f},  {0.5f, 1.0f, 0.6f},  {0, 1.0f + h, 0.6f}};
    roof.indices = {0, 2, 1, 3, 4, 5, 0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4, 2, 0, 3, 2, 3, 5};
    std::vector<InputMesh> table = {plane(3, 6), outward(roof, "roof", 2),
                                    box({-0.3f, 0.5f, -0.4f}, {0.3f, 0.55f, 0.4f}, "table", 3)};
    for (int k = 0; k < 4; ++k) {
        const float x = k & 1 ? 0.42f : -0.48f, z = k & 2 ? 0.52f : -0.58f;
        table.push_back(box({x, 0, z}, {x + 0.06f, 1.0f, z + 0.06f}, "post", 4 + k));
    }
    out.push_back({"table", shift(table)});
    out.push_back({"coil", shift({plane(3, 6), coil(0.5, 0.1, 0.3, 2.5, 0.15)})});
    return out;
}


// A bell on a short stem over a target ground: a 60-degree conical roof
// over a wall that leans out 2.8 degrees from the vertical as it goes down
// (faces 87.2 degrees from the horizontal: free, past the 87 at which
// faces carry snow), 1.5 m tall, its flat underside 2 cm over the ground.
// Snow sliding off the roof falls from the eave half a spacing out and
// meets the leaning wall ~0.3 m lower; a fall ray that went on into the
// solid came out of the underside onto the ground ~6 cm inside the rim,
// where the whole fall cone and the sky straight up are blocked (the
// dragon's falls through its own body, issue 25).
inline std::vector<InputMesh> bell() {
    const double top = 0.5 - 1.5 * std::tan(2.8 * snowfx::common::kPi / 180.0);
    const double cone = std::tan(60 * snowfx::common::kPi / 180.0);
    return {plane(3, 6), revolve({{0, 0}, {0.05, 0}, {0.05, 0.02}, {0.5, 0.02}, {top, 1.52}, {0, 1.52 + top * cone}}, 48,
                                 {0, 0}, "bell", 2)};
}

// A table top under a low flat roof (an occluder) with a skylight crossed by
// a bar, on four posts over a target ground. The table's samples under the
// skylight see the sky; those under the bar and the skylight's edges see it
// past the bar or the edge but have the roof 5 cm above them: once snow
// reaches them they are full holding patches, and what they cannot hold must
// not come to rest under the roof or under the table (the settling test puts
// the loose snow on them: settle_loose_snow).
inline std::vector<InputMesh> skylit_table() {
    std::vector<InputMesh> out = {plane(3, 6), box({-0.5f, 0.5f, -0.5f}, {0.5f, 0.55f, 0.5f}, "table", 2)};
    for (int k = 0; k < 4; ++k) {
        const float x = k & 1 ? 0.42f : -0.48f, z = k & 2 ? 0.42f : -0.48f;
        out.push_back(box({x, 0, z}, {x + 0.06f, 0.5f, z + 0.06f}, "post", 3 + uint32_t(k)));
    }
    // Roof slab 0.60..0.62 over |x|, |z| < 0.7 with a hole |x|, |z| < 0.12 and a bar |x| < 0.02 across it.
    const float y0 = 0.60f, y1 = 0.62f, R = 0.7f, a = 0.12f, b = 0.02f;
    const glm::vec3 lo[] = {{-R, y0, -R}, {-R, y0, a}, {-R, y0, -a}, {a, y0, -a}, {-b, y0, -a}};
    const glm::vec3 hi[] = {{R, y1, -a}, {R, y1, R}, {-a, y1, a}, {R, y1, a}, {b, y1, a}};
    for (int k = 0; k < 5; ++k) {
        InputMesh r = box(lo[k], hi[k], "roof", 7 + uint32_t(k));
        r.flags = SNOWFX_MESH_OCCLUDER;
        out.push_back(r);
    }
    return out;
}


// The blocked-sky tests' cover: default settings (stability, cohesion,
// patches on), a 5 cm fall through an 8-degree cone, 3 cm spacing.
inline plugin::cover::CoverSettings fall_settings() {
    plugin::cover::CoverSettings s;
    s.depth = 0.05;
    s.spread_deg = 8;
    s.rays = 32;
    s.sample_spacing = 0.03;
    return s;
}

// |deposited - retained - landed - left| / deposited.
inline double balance_error(const plugin::cover::Coverage& cov) {
    return std::abs(cov.mass_deposited_kg - cov.mass_retained_kg - cov.mass_landed_kg - cov.mass_left_kg) /
           cov.mass_deposited_kg;
}

}  // namespace snowfx::test
