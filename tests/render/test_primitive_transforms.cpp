// Every primitive follows its object's whole transform as a mesh file does:
// the plane, box, sphere, cylinder and terrain (which carry vertex normals)
// under rotations about X, Y and Z (90, 179, 180, 181 and 270 degrees) and
// under mirroring scales, against the same triangles written to a PLY file
// without normals and read back (the winding alone orients them), placed by
// the same transform. Both must give, ray by ray, the same hit, the same
// geometric normal, the normal the transform gives the object-space one
// (its inverse transpose: a mirror keeps the side a normal points to), a
// shading normal within a facet of it, and the same emission side, light
// sampling density and lighting of a receiver (an emissive plane turned 180
// degrees about X lights what is below it, as a ceiling panel does).
#include "render/geometry/embree_scene.h"
#include "snowfx/common/constants.h"
#include "render/lights/light_area.h"
#include "render_fixture.h"
#include "scene/mesh_io.h"
#include "scene/primitives.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cstdio>
#include <random>

using namespace snowfx;
using namespace snowfx::render;

namespace {

constexpr double kDeg = snowfx::common::kDegToRad;

std::shared_ptr<TriangleMesh> primitive(const std::string& kind) {
    ParamSet p = default_params(*primitive_params(kind));
    if (kind == "terrain") p.set("resolution", int64_t(24)), p.set("width", 4.0), p.set("depth", 4.0);
    if (kind == "plane") p.set("width", 2.0), p.set("depth", 2.0);
    if (kind == "sphere") p.set("segments", int64_t(32)), p.set("rings", int64_t(16));
    if (kind == "cylinder") p.set("segments", int64_t(24));
    return std::make_shared<TriangleMesh>(make_primitive(kind, p));
}

// The same triangles through a PLY file, without normals: the winding orients them.
std::shared_ptr<TriangleMesh> as_ply(const TriangleMesh& m) {
    TriangleMesh bare;
    bare.positions = m.positions;
    bare.indices = m.indices;
    return std::make_shared<TriangleMesh>(parse_ply(format_ply_binary(bare), "bare.ply"));
}

struct Transform {
    std::string label;
    glm::mat4 xf;
};

std::vector<Transform> transforms() {
    std::vector<Transform> t;
    for (int axis = 0; axis < 3; ++axis)
        for (double deg : {90.0, 179.0, 180.0, 181.0, 270.0}) {
            TransformDesc d;
            d.rotate[axis] = deg * kDeg;
            d.translate = {0.3, -0.2, 0.1};
            char buf[64];
            std::snprintf(buf, sizeof buf, "rotate %g deg about %c", deg, "XYZ"[axis]);
            t.push_back({buf, d.matrix()});
        }
    for (int axis = 0; axis < 3; ++axis) {
        TransformDesc d;
        d.scale = {1.3, 0.8, 1.1};
        d.scale[axis] = -d.scale[axis];
        d.rotate = {20 * kDeg, 0, 0};
        char buf[64];
        std::snprintf(buf, sizeof buf, "mirror %c, rotate 20 deg about X", "XYZ"[axis]);
        t.push_back({buf, d.matrix()});
    }
    return t;
}

FrameGeometry placed(std::shared_ptr<TriangleMesh> m, const glm::mat4& xf, bool instanced) {
    FrameGeometry g;
    if (instanced) {
        InstanceSet is;
        is.name = "object";
        is.prototypes = {{m, ""}};
        is.prototype_ids = {0};
        is.transforms = {xf};
        g.instances.push_back(is);
    } else {
        MeshObject o;
        o.name = "object";
        o.mesh = m;
        o.placement.xf = xf;
        g.meshes.push_back(o);
    }
    return g;
}

// A diffuse floor (albedo 0.5, `half` m each side of the origin) at y = 0,
// lit only by `emitter` (emission 2) placed by `xf`, seen straight down from
// `height` above point `at` with one bounce: its mean and standard error.
test::ImageStat floor_lit_by(std::shared_ptr<TriangleMesh> emitter, const glm::mat4& xf, const glm::vec3& at,
                             float height, float half, int spp) {
    test::TestScene t(8, 8);
    t.scene.camera.position = at + glm::vec3(0, height, 0);
    t.scene.camera.look_at = at;
    t.scene.camera.up = {0, 0, -1};
    t.scene.camera.fov = 0.3;
    t.scene.render.max_depth = 2;
    t.material("emitter", "diffuse").set("emission", glm::dvec3(2.0));
    t.material("floor", "diffuse").set("color", test::constant_texture(glm::dvec3(0.5)));
    t.mesh(std::move(emitter), "emitter", xf, 2);
    t.mesh(test::quad(half), "floor", glm::mat4(1), 3);
    return test::image_stat(t.render(spp), 0);
}

}  // namespace

TEST(PrimitiveTransforms, NormalsFollowTheWholeTransformAsAMeshFilesDo) {
    for (const std::string kind : {"plane", "box", "sphere", "cylinder", "terrain"}) {
        const auto mesh = primitive(kind);
        ASSERT_FALSE(mesh->normals.empty()) << kind << " has no vertex normals: the test needs them";
        const auto ply = as_ply(*mesh);
        for (const Transform& tf : transforms())
            for (bool instanced : {false, true}) {
                const FrameGeometry ga = placed(mesh, tf.xf, instanced), gb = placed(ply, tf.xf, instanced);
                auto mat = [](const std::string&, const std::string&) { return 0; };
                auto walk = [](int) { return false; };
                const RenderGeometry a(ga, mat, walk), b(gb, mat, walk);
                const glm::mat3 nt = glm::transpose(glm::inverse(glm::mat3(tf.xf)));
                const glm::vec3 centre(tf.xf[3]);
                std::mt19937 rng(3);
                std::normal_distribution<float> N;
                int hits = 0, bad = 0;
                std::string first;
                for (int i = 0; i < 400; ++i) {
                    const glm::vec3 dir = glm::normalize(glm::vec3(N(rng), N(rng), N(rng)));
                    Ray r;
                    r.o = centre - 6.0f * dir + 0.4f * glm::vec3(N(rng), N(rng), N(rng));
                    r.d = dir;
                    SurfaceHit ha, hb;
                    const bool fa = a.intersect(r, &ha), fb = b.intersect(r, &hb);
                    if (fa != fb) { ++bad; continue; }
                    if (!fa) continue;
                    ++hits;
                    // The object-space winding normal of the hit triangle, carried by the transform.
                    const uint32_t* idx = &mesh->indices[3 * size_t(ha.prim_id)];
                    const glm::vec3 p0 = mesh->positions[idx[0]], p1 = mesh->positions[idx[1]], p2 = mesh->positions[idx[2]];
                    const glm::vec3 expected = glm::normalize(nt * glm::cross(p1 - p0, p2 - p0));
                    // The interpolated object-space vertex normal, carried the same way.
                    const glm::vec2 bc = ha.bary;
                    const glm::vec3 n_obj = (1 - bc.x - bc.y) * mesh->normals[idx[0]] + bc.x * mesh->normals[idx[1]] +
                                            bc.y * mesh->normals[idx[2]];
                    const glm::vec3 expected_ns = glm::normalize(nt * n_obj);
                    const bool ok = ha.prim_id == hb.prim_id && std::abs(ha.t - hb.t) < 1e-4f &&
                                    glm::dot(ha.ng, hb.ng) > 0.9999f && glm::dot(hb.ng, expected) > 0.9999f &&
                                    glm::dot(ha.ns, expected_ns) > 0.9999f;
                    if (!ok && bad++ == 0) {
                        char buf[200];
                        std::snprintf(buf, sizeof buf, "ng primitive (%.3f %.3f %.3f) ply (%.3f %.3f %.3f) expected (%.3f %.3f %.3f) ns (%.3f %.3f %.3f)",
                                      ha.ng.x, ha.ng.y, ha.ng.z, hb.ng.x, hb.ng.y, hb.ng.z, expected.x, expected.y,
                                      expected.z, ha.ns.x, ha.ns.y, ha.ns.z);
                        first = buf;
                    }
                }
                EXPECT_GT(hits, 40) << kind << ", " << tf.label;
                EXPECT_EQ(bad, 0) << kind << ", " << tf.label << (instanced ? ", instanced" : ", static") << ": "
                                  << bad << " of " << hits << " hits differ; first: " << first;
            }
    }
}

// An emissive plane turned about X emits to the side its normal was turned
// to: seen from below and from above, and through next-event estimation onto
// a receiver below it, the same as the PLY quad with the same transform.
TEST(PrimitiveTransforms, TurnedEmissivePlaneEmitsAndLightsAsThePlyQuad) {
    for (double deg : {0.0, 90.0, 179.0, 180.0, 181.0, 270.0}) {
        double seen[2][2];  // [primitive / ply][from below / from above]
        double lit[2][2];   // receiver below, its mean and standard error
        for (int ply = 0; ply < 2; ++ply) {
            for (int below = 0; below < 2; ++below) {
                test::TestScene t(8, 8);
                t.scene.camera.position = {0, below ? -1.0 : 3.0, 0};
                t.scene.camera.look_at = {0, 1, 0};
                t.scene.camera.up = {0, 0, -1};
                t.scene.camera.fov = 0.3;
                t.material("panel", "diffuse").set("emission", glm::dvec3(2.0));
                TransformDesc d;
                d.rotate.x = deg * kDeg;
                d.translate = {0, 1, 0};
                const auto quad = primitive("plane");
                t.mesh(ply ? as_ply(*quad) : quad, "panel", d.matrix());
                const render::Film f = t.render(4);
                seen[ply][below] = test::image_stat(f, 0).mean;
            }
            // A diffuse receiver at y = 0 seen from the side above it, lit only by the panel.
            TransformDesc d;
            d.rotate.x = deg * kDeg;
            d.translate = {0, 1, 0};
            const auto quad = primitive("plane");
            const test::ImageStat s = floor_lit_by(ply ? as_ply(*quad) : quad, d.matrix(), {0, 0, 0}, 0.5f, 3, 64);
            lit[ply][0] = s.mean;
            lit[ply][1] = s.se;
        }
        // Facing down (turned 90 < deg < 270 about X) it is seen and lights from below.
        const double c = std::cos(deg * kDeg);
        const bool down = c < -1e-3, up = c > 1e-3;
        for (int ply = 0; ply < 2; ++ply) {
            const char* which = ply ? "PLY quad" : "plane primitive";
            if (down || up) {
                EXPECT_NEAR(seen[ply][1], down ? 2.0 : 0.0, 1e-3) << which << " turned " << deg << " deg, seen from below";
                EXPECT_NEAR(seen[ply][0], up ? 2.0 : 0.0, 1e-3) << which << " turned " << deg << " deg, seen from above";
            }
            if (down) {
                EXPECT_GT(lit[ply][0], 0.05) << which << " turned " << deg << " deg: the floor below is dark";
            }
            if (up) {
                EXPECT_LT(lit[ply][0], 1e-6) << which << " turned " << deg << " deg: lights the floor through its back";
            }
        }
        EXPECT_NEAR(lit[0][0], lit[1][0], 3 * std::hypot(lit[0][1], lit[1][1]) + 1e-6) << "turned " << deg << " deg";
        RecordProperty("floor_" + std::to_string(int(deg)), std::to_string(lit[0][0]));
    }
}

// Every emissive primitive (not only the plane), under every rotation and
// mirror of transforms(), lights a receiver below it exactly as the same
// triangles from a PLY file do: next-event estimation samples the light's
// triangles by their placed area and takes the emitting side from the placed
// normal, so a primitive whose normals or areas did not follow the transform
// would light the floor differently (or not at all through its back). Both
// renders use the same seed, so their difference is far below the combined
// standard error the tolerance takes (3 SE: a false alarm once in ~370).
TEST(PrimitiveTransforms, TurnedEmissivePrimitivesLightAsTheirPlyMeshes) {
    for (const std::string kind : {"plane", "box", "sphere", "cylinder", "terrain"}) {
        const auto mesh = primitive(kind);
        const auto ply = as_ply(*mesh);
        int dark_both = 0, cases = 0;
        for (const Transform& tf : transforms()) {
            double lit[2][2];
            for (int p = 0; p < 2; ++p) {
                // The floor seen from below the emitter, which is lifted 1.8 m
                // above it: the floor's light is all from it.
                const glm::mat4 lift = glm::translate(glm::mat4(1), glm::vec3(0, 2.0f, 0));
                const test::ImageStat s = floor_lit_by(p ? ply : mesh, lift * tf.xf, {0.3f, 0, 0.1f}, 0.4f, 20, 32);
                lit[p][0] = s.mean;
                lit[p][1] = s.se;
            }
            ++cases;
            if (lit[0][0] < 1e-4 && lit[1][0] < 1e-4) ++dark_both;
            EXPECT_NEAR(lit[0][0], lit[1][0], 3 * std::hypot(lit[0][1], lit[1][1]) + 1e-6)
                << kind << ", " << tf.label << ": primitive " << lit[0][0] << " PLY " << lit[1][0];
        }
        // The terrain and the plane are one-sided sheets; turned face-up
        // they light nothing below, but most of these turns face them down
        // or sideways. The closed shapes light the floor in every case.
        if (kind == "box" || kind == "sphere" || kind == "cylinder") {
            EXPECT_EQ(dark_both, 0) << kind << ": the floor is dark in " << dark_both << " of " << cases << " cases";
        } else {
            EXPECT_LT(dark_both, cases) << kind << ": the floor is dark in every case";
        }
    }
}
