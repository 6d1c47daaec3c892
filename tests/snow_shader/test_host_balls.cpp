// Host balls (object_boundary.h): a snow walk skips the host query of a step
// that stays inside a ball holding no host. The skipped query's answer was
// known, so the walk must be unchanged: the same random numbers give the
// same events, contacts, exit point, direction and weight, bit for bit. And
// the ball's radius (RenderGeometry::host_distance) must be a lower bound of
// the true distance to the host, or a step could pass through the host.
// Snow layers (3 mm and 2 cm, fresh-snow coefficients) on a host box, the
// set-up facing each of the six axis directions (so the host's top lies in
// each coordinate plane) and turned obliquely 1e4 m from the origin.
#include "render/geometry/embree_scene.h"
#include "render/materials/material_registry.h"
#include "render/materials/object_boundary.h"
#include "media/random_walk.h"
#include "media/safe_ball.h"
#include "scene/param_reader.h"
#include "scene/primitives.h"

#include <gtest/gtest.h>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace snowfx;
using namespace snowfx::render;

namespace {

std::shared_ptr<TriangleMesh> box(glm::dvec3 size) {
    ParamSet p = default_params(*primitive_params("box"));
    p.set("size", size);
    return std::make_shared<TriangleMesh>(make_primitive("box", p));
}

media::MediumCoefficients fresh_like() {
    media::MediumCoefficients m;
    m.sigma_t = glm::dvec3(3000.0);
    m.albedo = glm::dvec3(0.9999, 0.99995, 0.99999);
    m.g = 0.85;
    return m;
}

std::vector<std::pair<std::string, glm::mat4>> placements() {
    const glm::mat4 I(1);
    const float q = glm::half_pi<float>();
    return {{"+y", I},
            {"-y", glm::rotate(I, 2 * q, glm::vec3(1, 0, 0))},
            {"+x", glm::rotate(I, -q, glm::vec3(0, 0, 1))},
            {"-x", glm::rotate(I, q, glm::vec3(0, 0, 1))},
            {"+z", glm::rotate(I, q, glm::vec3(1, 0, 0))},
            {"-z", glm::rotate(I, -q, glm::vec3(1, 0, 0))},
            {"oblique, 1e4 m away",
             glm::translate(I, glm::vec3(7000, -5000, 6000)) * glm::rotate(I, 0.7f, glm::normalize(glm::vec3(1, 2, 3)))}};
}

// A 4 x 1 x 4 m host box (top at y = 0 before `place`) under a snow layer of
// `thickness` lying on it. Material 0: the host, 1: the snow.
FrameGeometry layer(double thickness, const glm::mat4& place) {
    FrameGeometry g;
    MeshObject host;
    host.name = "host";
    host.mesh = box({4, 1, 4});
    host.material = "host";
    host.placement.xf = place * glm::translate(glm::mat4(1), glm::vec3(0, -0.5f, 0));
    MeshObject snow;
    snow.name = "snow";
    snow.mesh = box({4, thickness, 4});
    snow.material = "snow";
    snow.placement.xf = place * glm::translate(glm::mat4(1), glm::vec3(0, float(thickness / 2), 0));
    g.meshes = {host, snow};
    return g;
}

struct LayerScene {
    FrameGeometry frame;
    RenderGeometry geo;
    std::vector<std::unique_ptr<Material>> materials;
    LayerScene(double thickness, const glm::mat4& place)
        : frame(layer(thickness, place)),
          geo(frame, [](const std::string& m, const std::string&) { return m == "host" ? 0 : 1; },
              [](int m) { return m == 1; }) {
        const MaterialType* diffuse = find_material_type("diffuse");
        ParamSet p = default_params(diffuse->params);
        TextureDesc t;
        t.value = glm::dvec3(0.3);
        p.set("color", t);
        materials.push_back(diffuse->create(p, MaterialContext{}));
        materials.push_back(nullptr);
    }
};

bool same(const media::WalkResult& a, const media::WalkResult& b) {
    return a.exited == b.exited && a.capped == b.capped && a.point == b.point && a.direction == b.direction &&
           a.normal == b.normal && a.weight == b.weight && a.bounces == b.bounces && a.contacts == b.contacts &&
           a.length == b.length;
}

}  // namespace

TEST(HostBalls, WalksAreBitIdenticalWithAndWithoutBalls) {
    const media::MediumCoefficients medium = fresh_like();
    const double reach = media::safe_ball_reach(medium);
    for (double thickness : {3e-3, 20e-3})
        for (const auto& [where, place] : placements()) {
            LayerScene s(thickness, place);
            auto at = [&](glm::dvec3 v) { return glm::dvec3(glm::dmat4(place) * glm::dvec4(v, 1)); };
            auto along = [&](glm::dvec3 v) { return glm::dvec3(glm::dmat4(place) * glm::dvec4(v, 0)); };
            std::mt19937_64 rng(uint64_t(thickness * 1e4) * 31 + where.size());
            std::uniform_real_distribution<double> U(-1, 1);
            int walks = 0, differ = 0, contacts = 0;
            ObjectBoundary::HostCounts with;
            uint64_t queries_without = 0;
            for (int i = 0; i < 300; ++i) {
                // A ray from 1 m above the layer, up to 45 degrees off the normal.
                const glm::dvec3 target(1.5 * U(rng), thickness, 1.5 * U(rng));
                const glm::dvec3 d = glm::normalize(glm::dvec3(0.7 * U(rng), -1, 0.7 * U(rng)));
                Ray cam;
                cam.o = glm::vec3(at(target - d / std::abs(d.y)));
                cam.d = glm::vec3(along(d));
                SurfaceHit h;
                if (!s.geo.intersect(cam, &h) || h.object != 1) continue;
                if (glm::dot(h.ng, cam.d) > 0) h.ng = -h.ng, h.ns = -h.ns;  // outward, as the integrator gives it
                const auto tracer = s.geo.object_tracer(h);
                ASSERT_TRUE(tracer);
                const glm::dvec3 wi = glm::normalize(glm::dvec3(cam.d));
                const media::WalkSettings settings;
                ObjectBoundary plain(*tracer, &s.materials), balls(*tracer, &s.materials, reach);
                media::Rng r1(media::mix_seed(uint64_t(i), 7)), r2(media::mix_seed(uint64_t(i), 7));
                const media::WalkResult a = media::random_walk(medium, settings, plain.start(), wi, plain, r1);
                const media::WalkResult b = media::random_walk(medium, settings, balls.start(), wi, balls, r2);
                ++walks;
                differ += same(a, b) ? 0 : 1;
                contacts += a.contacts;
                queries_without += plain.host_counts().queries;
                with.queries += balls.host_counts().queries;
                with.skipped += balls.host_counts().skipped;
                with.balls += balls.host_counts().balls;
            }
            const std::string what = std::to_string(thickness * 1e3) + " mm facing " + where;
            const bool far = where.find("1e4") != std::string::npos;
            EXPECT_GT(walks, 250) << what;
            EXPECT_EQ(differ, 0) << what << ": " << differ << " of " << walks << " walks changed";
            // Both answer every step: skipped + cast = the plain boundary's queries.
            EXPECT_EQ(with.queries + with.skipped, queries_without) << what;
            // Walks do reach the host (the comparison covers reflections) ...
            EXPECT_GT(contacts, 0) << what;
            // ... and balls answer most steps where the snow is deep beside the balls' float margin
            // (16 roundoffs of the coordinates: 1.1 cm 1e4 m out, where a 3 mm layer gets no ball).
            const double margin = 16 * 6e-8 * (far ? 1.2e4 : 4.0);
            if (thickness > 1.5 * margin)
                EXPECT_GT(double(with.skipped), 0.5 * double(queries_without))
                    << what << ": " << with.skipped << " of " << queries_without << " skipped, " << with.balls << " balls";
            else
                EXPECT_LE(with.skipped, queries_without) << what;
        }
}

// The ball's radius against the exact distance (double, from the float
// triangles the renderer holds) of points in the snow and just above the host.
TEST(HostBalls, DistanceIsALowerBoundAndNearlyTight) {
    for (const auto& [where, place] : placements()) {
        LayerScene s(0.05, place);
        const RenderObject& host = s.geo.objects()[0];
        ASSERT_EQ(host.name, "host");
        std::mt19937_64 rng(where.size());
        std::uniform_real_distribution<double> U(0, 1);
        int loose = 0;
        for (int i = 0; i < 400; ++i) {
            // Heights 1e-6 m to 5 cm above the host, log-uniform.
            const glm::dvec3 local(3 * U(rng) - 1.5, std::pow(10.0, -6 + 4.7 * U(rng)), 3 * U(rng) - 1.5);
            const glm::dvec3 p(glm::dmat4(place) * glm::dvec4(local, 1));
            double exact = 1e300;
            for (const HitTriangle& t : host.hit_triangles) {
                // The host's top face is one plane: the exact distance to each face's plane within its
                // extent is the distance to the box for these points (inside the top face's footprint).
                const glm::dvec3 a(t.p0), b(t.p1), c(t.p2);
                const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
                const double plane = std::abs(glm::dot(p - a, n));
                const glm::dvec3 q = p - glm::dot(p - a, n) * n;  // projection: inside the triangle?
                const double A = glm::dot(glm::cross(b - a, q - a), n), B = glm::dot(glm::cross(c - b, q - b), n),
                             C = glm::dot(glm::cross(a - c, q - c), n);
                if ((A >= 0 && B >= 0 && C >= 0) || (A <= 0 && B <= 0 && C <= 0)) exact = std::min(exact, plane);
            }
            ASSERT_LT(exact, 1.0) << where;
            const double r = s.geo.host_distance(p, 0.1);
            ASSERT_LE(r, exact) << where << " at height " << local.y << ": bound " << r << " > distance " << exact;
            // Tight up to the float margin (16 roundoffs of ~1e4 m: ~1e-2 m far out, ~1e-6 m near the origin).
            const double margin = 32 * 6e-8 * (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) + 0.1);
            loose += r < std::min(exact, 0.1) - margin ? 1 : 0;
        }
        EXPECT_EQ(loose, 0) << where;
    }
}
