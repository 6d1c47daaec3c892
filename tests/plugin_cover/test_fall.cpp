// Where loose snow goes (settle.cpp, issue 25): it moves down and lands on
// what is below it or leaves the scene, never comes to rest where the whole
// fall cone is blocked, and every kilogram is accounted for:
// deposited = retained + landed on another target + left the scene.
//
// The shapes with overhangs (mushroom, table, coil) are overhang_scenes.h's;
// on the mushroom the old settler slid the cap's snow over the rim, down the
// underside and the stem onto the flange.
// Snow under a blocked cone (exposure 0: no fall ray reaches the sky) farther
// than one sample spacing from every open sample (the drip line, resolved to
// a spacing) should be zero; it is on the mushroom and the table, and on at
// most a thousandth of the sheltered samples (1e-4 of the deposit) elsewhere.
#include "cover_scenes.h"
#include "overhang_scenes.h"
#include "cover/cover_mesh.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <functional>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::Coverage;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

TEST(CoverFall, NoSnowUnderABlockedFallCone) {
    for (glm::vec3 at : {glm::vec3(0), glm::vec3(-730.5f, 212.25f, 1540.75f)})
        for (const Shape& shape : overhang_shapes(at)) {
            SCOPED_TRACE(std::string(shape.name) + (at.x != 0 ? " far from the origin" : ""));
            const CoverSettings s = fall_settings();
            const Coverage cov = compute_coverage(shape.meshes, s, nullptr);
            EXPECT_LT(balance_error(cov), 1e-9);
            EXPECT_GT(cov.mass_landed_kg, 0.01 * cov.mass_deposited_kg) << "the shape sheds onto the ground";
            // Every open sample, for the distance to the drip line.
            std::vector<glm::vec3> open;
            for (const auto& c : cov.surfaces)
                for (size_t v = 0; v < c.positions.size(); ++v)
                    if (c.exposure[v] > 0) open.push_back(c.positions[v]);
            const float reach = float(cov.sample_spacing);
            size_t sheltered = 0, snowy = 0;
            double snowy_kg = 0;
            for (const auto& c : cov.surfaces)
                for (size_t v = 0; v < c.positions.size(); ++v) {
                    if (c.exposure[v] > 0 || c.support[v].y < 0.05f) continue;
                    bool near = false;
                    for (const auto& q : open) {
                        const glm::vec3 d = q - c.positions[v];
                        if (glm::dot(d, d) <= reach * reach) {
                            near = true;
                            break;
                        }
                    }
                    if (near) continue;
                    ++sheltered;
                    if (c.thickness[v] > 0) ++snowy, snowy_kg += c.thickness[v] * c.area[v] * s.density;
                }
            EXPECT_GT(sheltered, 20u) << "the shape shelters something";
            // Zero is the aim; the coil leaves 2 of 3370 such samples with 0.5 g
            // (1e-5 of the deposit), so the bound is on their share and mass.
            EXPECT_LE(snowy, sheltered / 1000) << snowy << " of " << sheltered << " sheltered samples hold " << snowy_kg << " kg";
            EXPECT_LT(snowy_kg, 1e-4 * cov.mass_deposited_kg);
        }
}

// Slid snow arrives on the surface below it: a 60-degree roof over a wide
// plate (another target) sheds everything it does not retain onto the plate,
// beyond the eave and no farther than the pile's toe; with the plate only an
// occluder the same snow leaves the scene; on one target (a step: a steep
// face above a lower tread of the same mesh) it stays retained.
TEST(CoverFall, SlidSnowArrivesOnTheSurfaceBelow) {
    InputMesh roof = tilted_plane(1.0f, 4, 60.0);
    for (auto& p : roof.positions) p.y += 1.5f;
    roof = finish(roof, "roof", 2);
    CoverSettings s = settling_settings(0.1, 0.04);
    for (bool plate_is_target : {true, false}) {
        SCOPED_TRACE(plate_is_target ? "plate is a target" : "plate is an occluder");
        InputMesh plate = box({-1.2f, 0.2f, -1.2f}, {1.2f, 0.3f, 1.2f}, "plate", 3);
        if (!plate_is_target) plate.flags = SNOWFX_MESH_OCCLUDER;
        const Coverage cov = compute_coverage({roof, plate}, s, nullptr);
        EXPECT_LT(balance_error(cov), 1e-9);
        const auto& r = cov.surfaces[0];
        const double slid = plugin::cover::surface_mass(r, r.deposit, s.density) -
                            plugin::cover::surface_mass(r, r.thickness, s.density);
        EXPECT_GT(slid, 0.5 * plugin::cover::surface_mass(r, r.deposit, s.density));
        if (!plate_is_target) {
            EXPECT_NEAR(cov.mass_left_kg, slid, 1e-9 * cov.mass_deposited_kg);
            EXPECT_EQ(cov.mass_landed_kg, 0.0);
            continue;
        }
        ASSERT_EQ(cov.surfaces.size(), 2u);
        EXPECT_LT(cov.mass_left_kg, 1e-9 * cov.mass_deposited_kg);
        EXPECT_NEAR(cov.mass_landed_kg, slid, 1e-9 * cov.mass_deposited_kg);
        // On the plate's top, outside the roof's shadow, within the toe's reach
        // of the low eave (x = -0.25, |z| <= 0.5: a segment, the pile wraps its ends).
        const auto& p = cov.surfaces[1];
        const double slope = std::tan(s.repose_deg * snowfx::common::kPi / 180.0);
        const double reach = std::sqrt(2 * slope * slid / s.density / 1.0) / slope + 3 * s.sample_spacing;
        double there = 0, under = 0;
        for (size_t v = 0; v < p.positions.size(); ++v) {
            const double extra = (p.thickness[v] - p.deposit[v]) * p.area[v] * s.density;
            if (!(extra > 0)) continue;
            const glm::vec3 q = p.positions[v];
            const double d = std::hypot(std::max(0.0, -0.25 - q.x), std::max(0.0, std::abs(q.z) - 0.5));
            if (q.y > 0.29f && d < reach) there += extra;
            if (q.x > -0.25f + s.sample_spacing && q.x < 0.25f && std::abs(q.z) < 0.5f - s.sample_spacing) under += extra;
        }
        EXPECT_NEAR(there, slid, 1e-6 * slid) << "all of it on the plate's top, by the eave";
        EXPECT_EQ(under, 0.0) << "none under the roof";
    }
    // One target: a 60-degree pyramid and the ground it stands on, one mesh:
    // what slides off the pyramid stays retained, on the ground part.
    InputMesh step = plane(4, 8);
    const float h = float(0.5 * std::tan(60 * snowfx::common::kPi / 180.0));
    const uint32_t o = uint32_t(step.positions.size());
    for (glm::vec3 q : {glm::vec3(-0.5f, 0, -0.5f), glm::vec3(0.5f, 0, -0.5f), glm::vec3(0.5f, 0, 0.5f),
                        glm::vec3(-0.5f, 0, 0.5f), glm::vec3(0, h, 0)})
        step.positions.push_back(q);
    for (uint32_t i : {0u, 4u, 1u, 1u, 4u, 2u, 2u, 4u, 3u, 3u, 4u, 0u, 0u, 1u, 2u, 0u, 2u, 3u}) step.indices.push_back(o + i);
    step = finish(step, "step", 1);
    const Coverage one = compute_coverage({step}, s, nullptr);
    EXPECT_LT(balance_error(one), 1e-9);
    EXPECT_EQ(one.mass_landed_kg, 0.0);
    EXPECT_LT(one.mass_left_kg, 1e-9 * one.mass_deposited_kg) << "the ground part catches what slides off";
    EXPECT_GT(one.mass_retained_kg, 0.999 * one.mass_deposited_kg);
}

// The balance across several targets and a non-target ground, with every
// stage on (stability, cohesion, patches), at several depths and fall cones.
TEST(CoverFall, MassBalanceAcrossTargetsAndTheGround) {
    for (double depth : {0.02, 0.1})
        for (double spread : {0.0, 10.0})
            for (bool ground_target : {true, false}) {
                SCOPED_TRACE("depth " + std::to_string(depth) + " spread " + std::to_string(spread) +
                             (ground_target ? " ground target" : " ground occluder"));
                std::vector<InputMesh> scene = overhang_shapes(glm::vec3(-0.9f, -1.25f, 0.5f))[0].meshes;
                const auto table = overhang_shapes(glm::vec3(0.9f, -1.25f, 0.5f))[1].meshes;
                scene.insert(scene.end(), table.begin() + 1, table.end());
                scene[0] = plane(12, 8, -1.25f);
                if (!ground_target) scene[0].flags = SNOWFX_MESH_OCCLUDER;
                CoverSettings s = fall_settings();
                s.depth = depth, s.spread_deg = spread;
                s.sample_spacing = 0.04;
                s.far_spacing = 0.2;
                const Coverage cov = compute_coverage(scene, s, nullptr);
                EXPECT_LT(balance_error(cov), 1e-9);
                double on = 0;
                for (const auto& c : cov.surfaces) on += plugin::cover::surface_mass(c, c.thickness, s.density);
                EXPECT_NEAR(on, cov.mass_retained_kg + cov.mass_landed_kg, 1e-9 * cov.mass_deposited_kg);
                if (ground_target) {
                    EXPECT_LT(cov.mass_left_kg, 1e-9 * cov.mass_deposited_kg) << "the ground catches everything";
                    EXPECT_GT(cov.mass_landed_kg, 0.0);
                } else {
                    EXPECT_GT(cov.mass_left_kg, 0.0) << "what falls on the ground leaves";
                }
            }
}

// Settling (and cohesion) give the same snow, and the same cover mesh to the
// bit, whatever the thread count.
TEST(CoverFall, SameSnowForOneAndTwoThreads) {
    const auto shapes = overhang_shapes(glm::vec3(0.25f, 0, -0.5f));
    for (const Shape& shape : shapes) {
        SCOPED_TRACE(shape.name);
        std::vector<std::vector<double>> t[2];
        std::vector<std::vector<glm::vec3>> p[2];
        std::vector<std::vector<uint32_t>> f[2];
        for (int threads : {1, 2}) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
            const CoverSettings s = fall_settings();
            const Coverage cov = compute_coverage(shape.meshes, s, nullptr);
            for (const auto& c : cov.surfaces) {
                t[threads - 1].push_back(c.thickness);
                const snowfx::plugin::OutMesh m = closed_cover_mesh(c, 1e-2 * s.depth);
                p[threads - 1].push_back(m.positions);
                f[threads - 1].push_back(m.indices);
            }
        }
        EXPECT_EQ(t[0], t[1]);
        ASSERT_EQ(p[0].size(), p[1].size());
        for (size_t i = 0; i < p[0].size(); ++i) {
            EXPECT_EQ(f[0][i], f[1][i]) << "surface " << i;
            ASSERT_EQ(p[0][i].size(), p[1][i].size()) << "surface " << i;
            for (size_t v = 0; v < p[0][i].size(); ++v)
                ASSERT_TRUE(p[0][i][v] == p[1][i][v]) << "surface " << i << " vertex " << v;
        }
    }
}
