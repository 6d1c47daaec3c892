// The resampler is scale- and translation-exact (docs/cover.md "The
// scale-exactness rule"): resampling a scene scaled by k (or moved by t)
// gives the same vertices, in the same order, at k times (or t plus) the
// positions of the unmoved scene's, to float rounding. Every later stage is
// written in lengths relative to the depth and the spacing, so this is what
// lets a scene and its depth scaled together give the scaled snow.
#include "cover_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::cover::resample_targets;

namespace {

using Transform = std::function<glm::dvec3(const glm::dvec3&)>;

void transform_mesh(InputMesh& m, const Transform& T) {
    for (auto& p : m.positions) p = glm::vec3(T(glm::dvec3(p)));
    m.normals = plugin::core::vertex_normals(m.positions, m.indices);
}

// A box turned about two axes (no edge along a coordinate axis).
InputMesh turned_box(glm::vec3 lo, glm::vec3 hi, double a, double b, const char* name, uint32_t id) {
    InputMesh m = box(lo, hi, name, id);
    for (auto& p : m.positions) {
        const glm::dvec3 q(p);
        const glm::dvec3 r(q.x * std::cos(a) - q.y * std::sin(a), q.x * std::sin(a) + q.y * std::cos(a), q.z);
        p = glm::vec3(glm::dvec3(r.x, r.y * std::cos(b) - r.z * std::sin(b), r.y * std::sin(b) + r.z * std::cos(b)));
    }
    return finish(std::move(m), name, id);
}

struct Case {
    const char* name;
    std::vector<InputMesh> scene;
    double spacing;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    // The lantern: a ground reaching beyond the others (graded, longest-edge
    // bisection) round a post and a roof (uniform, red-green), with square
    // faces and edges at whole multiples of the spacing: ties everywhere.
    out.push_back({"lantern", {plane(4, 8), box({-0.3f, 0, -0.3f}, {0.3f, 0.8f, 0.3f}, "post", 2),
                               box({-0.6f, 0.8f, -0.6f}, {0.6f, 0.9f, 0.6f}, "roof", 3)}, 0.04});
    // One box alone (uniform), its edges 0.5, 1 and 2 spacings long times powers of two.
    out.push_back({"box", {box({-0.4f, -0.2f, -0.1f}, {0.4f, 0.2f, 0.1f})}, 0.05});
    // A turned box on a tilted slope: no tie with the axes.
    out.push_back({"turned", {tilted_plane(3, 6, 30), turned_box({-0.25f, 0.1f, -0.2f}, {0.25f, 0.6f, 0.2f}, 0.4, 0.3, "block", 2)}, 0.05});
    return out;
}

CoverSettings settings(double spacing) {
    CoverSettings s;
    s.sample_spacing = spacing;
    s.depth = 2.5 * spacing;  // (the grading's margin holds the depth)
    return s;
}

// Resamples `c` and its image under T (T's spacing `k` times c's) and checks
// vertex by vertex that resample(T scene) = T(resample(scene)).
void expect_exact(const Case& c, const Transform& T, double k, const char* what) {
    SCOPED_TRACE(std::string(c.name) + ", " + what);
    std::vector<InputMesh> moved = c.scene;
    for (auto& m : moved) transform_mesh(m, T);
    double used_a = 0, used_b = 0;
    auto a = resample_targets(c.scene, settings(c.spacing), used_a);
    auto b = resample_targets(moved, settings(k * c.spacing), used_b);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_NEAR(used_b, k * used_a, 1e-12 * used_b);
    for (size_t i = 0; i < a.size(); ++i) {
        SCOPED_TRACE(a[i].name);
        ASSERT_EQ(a[i].positions.size(), b[i].positions.size()) << "same vertices";
        ASSERT_TRUE(a[i].indices == b[i].indices) << "same triangles";
        // Tolerance: each vertex is a midpoint of midpoints, made in P passes
        // from the input; a float midpoint is within half an ulp of the exact
        // one, and the input's own transform adds another half ulp. So
        // resample(T scene) is within (P + 1)/2 ulps of T(exact), and
        // T(resample(scene)) within k (P + 1)/2 ulps of the unmoved scene's,
        // an ulp being 2^-23 of the largest coordinate there. P: halving the
        // longest input edge L down to the spacing takes log2(L / spacing)
        // passes, and longest-edge bisection needs two passes per halving.
        double L = 0, ra = 0, rb = 0;
        for (const auto& m : c.scene)
            for (size_t f = 0; f + 2 < m.indices.size(); f += 3)
                for (int e = 0; e < 3; ++e)
                    L = std::max(L, double(glm::length(m.positions[m.indices[f + e]] - m.positions[m.indices[f + (e + 1) % 3]])));
        for (const auto& p : a[i].positions) ra = std::max(ra, double(glm::length(p)));
        for (const auto& p : b[i].positions) rb = std::max(rb, double(glm::length(p)));
        const double P = 2 * std::ceil(std::log2(L / used_a)) + 2;
        const double ulp = std::ldexp(1.0, -23);
        const double tol = 0.5 * (P + 1) * ulp * (std::sqrt(3.0) * rb + k * std::sqrt(3.0) * ra);
        size_t off = 0;
        double worst = 0;
        for (size_t v = 0; v < a[i].positions.size(); ++v) {
            const double d = glm::length(glm::dvec3(b[i].positions[v]) - T(glm::dvec3(a[i].positions[v])));
            off += d > tol, worst = std::max(worst, d);
        }
        EXPECT_EQ(off, 0u) << off << " of " << a[i].positions.size() << " vertices off their image; worst " << worst
                           << " m, tolerance " << tol << " m";
    }
}

}  // namespace

TEST(Resample, ScaledSceneGivesTheScaledSamples) {
    for (const Case& c : cases())
        for (double k : {3.0, 1.0 / 3.0}) expect_exact(c, [k](const glm::dvec3& p) { return k * p; }, k, k > 1 ? "x3" : "x1/3");
}

TEST(Resample, MovedSceneGivesTheMovedSamples) {
    // Far from the origin. At 1e4 m a float keeps 1 mm, so the moved input
    // is itself off by up to half a millimetre: the resampler's length ties
    // (1 %, core/mesh.h) hold it only for edges of more than ~20 cm there.
    // The cases are made 20 times larger (edges of 0.4 m and more).
    const glm::dvec3 t(1e4, 2e3, -1e4);
    for (Case c : cases()) {
        for (auto& m : c.scene) transform_mesh(m, [](const glm::dvec3& p) { return 20.0 * p; });
        c.spacing *= 20;
        expect_exact(c, [t](const glm::dvec3& p) { return p + t; }, 1.0, "x20, moved to 1e4 m");
    }
}

TEST(Resample, TurnedSceneGivesTheTurnedSamples) {
    // Snow falls along -y, so a turn about the vertical leaves the problem
    // as it was. Quarter turns are exact in float (they swap and negate
    // coordinates), so every coordinate plane a face can lie in (x = c,
    // z = c) maps onto the other: the samples must turn with the scene.
    for (const Case& c : cases())
        for (int q : {1, 2, 3}) {
            const Transform T = [q](const glm::dvec3& p) {
                glm::dvec3 r = p;
                for (int i = 0; i < q; ++i) r = {r.z, r.y, -r.x};
                return r;
            };
            expect_exact(c, T, 1.0, q == 1 ? "turned 90 deg" : q == 2 ? "turned 180 deg" : "turned 270 deg");
        }
}
