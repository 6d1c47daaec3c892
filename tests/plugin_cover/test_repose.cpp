// Settling of the snow that slides (settle.cpp): bounded piles below steep
// faces, no spikes, and the repose pile (docs/cover.md checks 6 and 7).
//
// Bound on a pile. Snow sliding off a steep face of horizontal run R (per
// unit length of its bottom edge) brings the volume V = h0 * R * (1 - dusting)
// to the foot; resting at the repose slope s = tan(repose) against the face
// (one-sided), its cross-section h^2 / (2 s) = V gives the height
// h = sqrt(2 s V). On top of the ground's own h0, and allowing one sample
// spacing of repose slope for the discretisation, no vertex may exceed
// h0 + sqrt(2 s V) + s * spacing. (The old single-vertex deposit put the
// whole column's mass on one vertex: V * spacing / spacing^2, unbounded as
// the spacing shrinks.)
//
// No spikes. The smoothness criterion is check 6 itself: on ground that can
// hold snow (tilt below repose - 5 deg), every triangle carrying slid snow
// has a snow-top slope of at most repose + 1 deg. A spike of height d on one
// vertex makes a slope of about d / spacing, so this bounds any vertex to its
// neighbours' snow top plus tan(repose + 1 deg) * edge length.
#include "cover_scenes.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoveredSurface;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

namespace {

constexpr double kH0 = 0.1;

CoverSettings settings(double spacing) { return settling_settings(kH0, spacing); }

double tilt_deg(const glm::vec3& n) { return glm::degrees(std::acos(std::clamp(double(n.y), -1.0, 1.0))); }

// Snow top height of a vertex that can hold snow: y + vertical depth.
double top(const CoveredSurface& c, size_t v) { return c.positions[v].y + c.thickness[v] / c.support[v].y; }

// Largest snow-top slope (deg) over triangles of holding vertices (tilt <=
// repose - 5) that carry slid snow (thickness above the deposit) and pass `keep`.
template <class Keep>
double max_loose_slope_deg(const CoveredSurface& c, double repose, Keep keep) {
    double worst = 0;
    for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
        const uint32_t* t = &c.indices[f];
        bool holding = true, loose = false, kept = true;
        for (int k = 0; k < 3; ++k) {
            holding &= tilt_deg(c.support[t[k]]) <= repose - 5;
            loose |= c.thickness[t[k]] > c.deposit[t[k]] + 1e-9;
            kept &= keep(c.positions[t[k]]);
        }
        if (!holding || !loose || !kept) continue;
        const glm::dvec3 p0 = c.positions[t[0]], p1 = c.positions[t[1]], p2 = c.positions[t[2]];
        const double e1x = p1.x - p0.x, e1z = p1.z - p0.z, e2x = p2.x - p0.x, e2z = p2.z - p0.z;
        const double det = e1x * e2z - e1z * e2x;
        if (std::abs(det) < 1e-12) continue;
        const double d1 = top(c, t[1]) - top(c, t[0]), d2 = top(c, t[2]) - top(c, t[0]);
        const double gx = (d1 * e2z - e1z * d2) / det, gz = (e1x * d2 - e2x * d1) / det;
        worst = std::max(worst, glm::degrees(std::atan(std::hypot(gx, gz))));
    }
    return worst;
}

// A closed square pyramid (outward normals), base half-width b on y = 0, faces at `deg`.
InputMesh pyramid(float b, double deg) {
    InputMesh m;
    const float h = float(b * std::tan(deg * snowfx::common::kPi / 180.0));
    m.positions = {{-b, 0, -b}, {b, 0, -b}, {b, 0, b}, {-b, 0, b}, {0, h, 0}};
    m.indices = {0, 4, 1, 1, 4, 2, 2, 4, 3, 3, 4, 0, 0, 1, 2, 0, 2, 3};
    return finish(std::move(m), "pyramid", 2);
}

}  // namespace

TEST(CoverRepose, PyramidIsClosedAndOutward) {
    auto m = pyramid(0.5f, 60);
    auto r = plugin::core::check_closed_mesh(m.positions, m.indices);
    ASSERT_TRUE(r.watertight() && r.oriented());
    EXPECT_GT(r.volume, 0) << "outward: the ground inside it is recognised as inside a solid";
}

TEST(CoverRepose, SlopeSweepOntoAnApronStaysBounded) {
    const double spacing = 0.05, W = 1.2, s = std::tan(50 * snowfx::common::kPi / 180.0);
    for (double deg : {30.0, 47.0, 55.0, 65.0, 80.0}) {
        SCOPED_TRACE("tilt " + std::to_string(deg));
        // A ramp of slope length W whose low edge (x = x0) rests on the ground.
        InputMesh ramp = tilted_plane(float(W), 4, deg);
        const double a = deg * snowfx::common::kPi / 180.0, x0 = -0.5 * W * std::cos(a);
        for (auto& p : ramp.positions) p.y += float(0.5 * W * std::sin(a));
        ramp = finish(ramp, "ramp", 2);
        std::vector<InputMesh> scene = {plane(4, 4), ramp};
        CoverSettings cs = settings(spacing);
        auto cov = compute_coverage(scene, cs, nullptr);
        ASSERT_EQ(cov.surfaces.size(), 2u);
        EXPECT_NEAR(cov.mass_on_targets_kg() + cov.mass_left_kg, cov.mass_deposited_kg, 1e-6 * cov.mass_deposited_kg);
        EXPECT_LT(cov.mass_left_kg, 1e-9 * cov.mass_deposited_kg) << "the apron catches everything";
        const auto& ground = cov.surfaces[0];
        const auto& slope = cov.surfaces[1];
        const double slid = plugin::cover::surface_mass(slope, slope.deposit, cs.density) -
                            plugin::cover::surface_mass(slope, slope.thickness, cs.density);
        const double V = slid / cs.density / W;  // m^3 per metre of the low edge
        const double bound = kH0 + std::sqrt(2 * s * V) + s * spacing;
        double deepest = 0, near_edge = 0;
        const double reach = std::sqrt(2 * s * V) / s + 2 * spacing;  // the pile's toe
        for (size_t v = 0; v < ground.positions.size(); ++v) {
            deepest = std::max(deepest, ground.thickness[v]);
            const glm::vec3 p = ground.positions[v];
            // Within the toe's reach of the low edge (a segment; the pile wraps its ends).
            if (std::hypot(std::max(0.0, x0 - p.x), std::max(0.0, std::abs(p.z) - 0.5 * W)) < reach)
                near_edge += (ground.thickness[v] - ground.deposit[v]) * ground.area[v] * cs.density;
        }
        EXPECT_LE(deepest, bound) << "pile bound from the slid volume " << V << " m^3/m";
        for (size_t v = 0; v < slope.positions.size(); ++v)
            EXPECT_LE(slope.thickness[v], kH0 * std::cos(a) * (1 + 1e-6)) << "nothing piles up on the ramp itself";
        EXPECT_NEAR(near_edge, slid, 1e-6 * std::max(slid, 1e-3)) << "slid snow rests at the ramp's foot";
        // Outside the ramp's footprint (the ground under it is the obstacle).
        double slope_deg = max_loose_slope_deg(ground, 50, [&](const glm::vec3& p) { return p.x < x0 - 1e-4; });
        EXPECT_LE(slope_deg, 51.0) << "no spike: no loose-snow slope above repose + 1 deg";
    }
}

TEST(CoverRepose, PyramidShedsIntoABoundedRing) {
    const double spacing = 0.04, b = 0.5, s = std::tan(50 * snowfx::common::kPi / 180.0);
    std::vector<InputMesh> scene = {plane(4, 4), pyramid(float(b), 60)};
    CoverSettings cs = settings(spacing);
    auto cov = compute_coverage(scene, cs, nullptr);
    ASSERT_EQ(cov.surfaces.size(), 2u);
    EXPECT_NEAR(cov.mass_on_targets_kg() + cov.mass_left_kg, cov.mass_deposited_kg, 1e-6 * cov.mass_deposited_kg);
    EXPECT_LT(cov.mass_left_kg, 1e-9 * cov.mass_deposited_kg);
    const auto& ground = cov.surfaces[0];
    const auto& pyr = cov.surfaces[1];
    const double slid = plugin::cover::surface_mass(pyr, pyr.deposit, cs.density) -
                        plugin::cover::surface_mass(pyr, pyr.thickness, cs.density);
    // (Within 5 %: a base-edge vertex's area mixes its faces; the edge band is ~4 % at this spacing.)
    EXPECT_NEAR(slid, 0.9 * kH0 * (2 * b) * (2 * b) * cs.density, 0.05 * slid) << "60-degree faces keep the dusting";
    // A face is a triangle: the snow above the middle of a base edge comes from
    // the longest run, b; on average per metre of perimeter from b / 2.
    const double V = slid / cs.density / (8 * b), V_mid = 2 * V;
    const double bound = kH0 + std::sqrt(2 * s * V_mid) + s * spacing;
    double deepest = 0, inside = 0;
    for (size_t v = 0; v < ground.positions.size(); ++v) {
        deepest = std::max(deepest, ground.thickness[v]);
        const glm::vec3 p = ground.positions[v];
        if (std::max(std::abs(p.x), std::abs(p.z)) < b - spacing) inside += ground.thickness[v];
    }
    EXPECT_LE(deepest, bound);
    EXPECT_GT(deepest, kH0 + 0.5 * std::sqrt(2 * s * V)) << "the slid snow piles at the foot";
    EXPECT_EQ(inside, 0.0) << "no snow inside the pyramid";
    for (size_t v = 0; v < pyr.positions.size(); ++v) EXPECT_LE(pyr.thickness[v], kH0 * 0.5 + 1e-9) << "no spike on the pyramid";
    double slope_deg = max_loose_slope_deg(ground, 50, [&](const glm::vec3& p) {
        return std::max(std::abs(p.x), std::abs(p.z)) > b + 1e-4;
    });
    EXPECT_LE(slope_deg, 51.0);
}

// Check 6: snow put on one point of flat ground settles into a cone with flank
// angle repose +- 2 deg, in every direction, and no slope above repose + 1 deg.
TEST(CoverRepose, PointDepositSettlesIntoAReposeCone) {
    for (double repose : {50.0, 39.0}) {
        SCOPED_TRACE("repose " + std::to_string(repose));
        const double spacing = 0.02, s = std::tan(repose * snowfx::common::kPi / 180.0), R = 0.5;
        std::vector<InputMesh> scene = {plane(2, 2)};
        CoverSettings cs = settings(spacing);
        cs.repose_deg = repose;
        double used = 0;
        auto surfaces = plugin::cover::resample_targets(scene, cs, used);
        plugin::core::RayScene rays;
        plugin::cover::build_occluder_scene(rays, surfaces, scene);
        auto& c = surfaces[0];
        size_t centre = 0;
        for (size_t v = 0; v < c.positions.size(); ++v)
            if (glm::length(c.positions[v]) < glm::length(c.positions[centre])) centre = v;
        // The mass of a repose cone of base radius R: rho * pi R^3 s / 3.
        const double M = cs.density * snowfx::common::kPi * R * R * R * s / 3.0;
        c.exposure.assign(c.positions.size(), 1.0f);  // open sky (the settling needs it; no occlusion pass here)
        std::vector<std::vector<double>> loose(1, std::vector<double>(c.positions.size(), 0.0));
        loose[0][centre] = M;
        const auto settled = plugin::cover::settle_loose_snow(surfaces, rays, cs, used, 2.0, loose, nullptr);
        EXPECT_EQ(settled.left_kg, 0.0);
        EXPECT_EQ(settled.landed_kg, 0.0);
        EXPECT_NEAR(plugin::cover::surface_mass(c, c.thickness, cs.density), M, 1e-9 * M) << "mass conserved";
        // Flank: fit top height against horizontal distance r from the centre, per
        // 45-degree sector, over the middle of the flank (away from apex and toe).
        const glm::vec3 o = c.positions[centre];
        double rmax = 0;
        for (size_t v = 0; v < c.positions.size(); ++v)
            if (c.thickness[v] > 1e-6) rmax = std::max(rmax, double(glm::length(c.positions[v] - o)));
        EXPECT_NEAR(rmax, R, 0.15 * R) << "the cone's base radius";
        for (int sector = 0; sector < 8; ++sector) {
            double n = 0, sr = 0, sh = 0, srr = 0, srh = 0;
            for (size_t v = 0; v < c.positions.size(); ++v) {
                const glm::vec3 d = c.positions[v] - o;
                const double r = std::hypot(d.x, d.z);
                int sec = int(std::floor((std::atan2(d.z, d.x) + snowfx::common::kPi) / (snowfx::common::kPi / 4))) % 8;
                if (sec != sector || r < 0.25 * rmax || r > 0.75 * rmax) continue;
                const double h = c.thickness[v];
                n += 1, sr += r, sh += h, srr += r * r, srh += r * h;
            }
            ASSERT_GT(n, 20);
            const double fitted = -(n * srh - sr * sh) / (n * srr - sr * sr);
            EXPECT_NEAR(glm::degrees(std::atan(fitted)), repose, 2.0) << "sector " << sector;
        }
        EXPECT_LE(max_loose_slope_deg(c, 90, [](const glm::vec3&) { return true; }), repose + 1.0);
    }
}

TEST(CoverRepose, SameInputSameSettledSnow) {
    std::vector<InputMesh> scene = {plane(4, 4), pyramid(0.5f, 60)};
    CoverSettings cs = settings(0.05);
    auto a = compute_coverage(scene, cs, nullptr);
    auto b = compute_coverage(scene, cs, nullptr);
    for (size_t si = 0; si < a.surfaces.size(); ++si) EXPECT_EQ(a.surfaces[si].thickness, b.surfaces[si].thickness);
}
