// Piles made by settling stand at the repose angle (issue 25; settle_pile.cpp).
//
// Snow poured on one point of a host (a flat patch; a raised table, so it
// spills over the rim onto the ground; a rough heightfield) is settled alone
// (settle_loose_snow), at the origin and at 1e4 m, level or with the whole
// scene tilted about x or about z (25 deg, or repose - 10 where that is
// less, so the host still holds) and turned about y, at repose angles of 30,
// 38 and 45 deg. Measured at the settle's own scale (repose_measure.h), on
// the snow that is free to move:
//  * upper: every resting node edge with loose snow stands at most
//    tan(repose) (1 + 0.5 %) above its neighbour's top (or a lower rim's
//    surface), beyond the smallest move; node triangles whose three nodes
//    carry loose snow have a top gradient of at most tan(repose) (1 + 0.5 %)
//    beyond what the smallest move tilts them by. Not measured, and why:
//    a neighbour under a blocked sky (slid snow may not spread there,
//    issue 25), one standing up to the overhang above it (no room: the
//    snow beside it leans on the overhang), a shedding patch rising above
//    (a wall the pile leans on). A steep patch the pile has buried is
//    measured: it is the pile's bed now.
//  * not below: where the pile is supply-limited (a cone poured from one
//    point; on the table, its top up to the rim) its flank stands at the
//    repose angle: the median snow-top gradient of the node triangles on the
//    flank (loose snow deeper than a quarter of the deepest, away from the
//    apex) is within 1.5 deg of it. The settler relaxes a slope above
//    tan (1 + tol) to tan (1 - tol), so a flank it shaped lies within
//    +-0.2 deg; 1.5 deg leaves room for the node triangles' shapes (a
//    triangle across the cone's ridge lines reads lower) and is still far
//    below the 5 deg a pile stopping early (the retention band) would show.
//  * mass: poured = on the targets + left, to 1e-9 relative.
// On main (7ddea93) the table tilted 25 deg about z failed: the ground node
// on the foot line of the table's vertical side wall got 4.7 mm of
// clearance from a vertical ray grazing that wall, so it took no snow and
// the pile beside it stood 0.07-0.10 m above it (triangles at 81-84 deg);
// clearance.h now looks past such a face.
#include "cover/clearance.h"
#include "cover_scenes.h"
#include "repose_measure.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <sstream>

using namespace snowfx;
using namespace snowfx::test;

namespace {

enum class Host { flat, table, rough };

struct Pose {
    const char* name;
    glm::dvec3 at;
    double tilt_x_deg, tilt_z_deg, yaw_deg;
};

glm::dvec3 posed(const Pose& q, glm::dvec3 p) {
    const double y = glm::radians(q.yaw_deg), a = glm::radians(q.tilt_x_deg), b = glm::radians(q.tilt_z_deg);
    p = {p.x, p.y * std::cos(a) - p.z * std::sin(a), p.y * std::sin(a) + p.z * std::cos(a)};  // about x
    p = {p.x * std::cos(b) - p.y * std::sin(b), p.x * std::sin(b) + p.y * std::cos(b), p.z};  // about z
    p = {p.x * std::cos(y) + p.z * std::sin(y), p.y, -p.x * std::sin(y) + p.z * std::cos(y)};  // about y
    return p + q.at;
}

// The inverse of posed (the host's own frame).
glm::dvec3 unposed(const Pose& q, glm::dvec3 p) {
    const double y = glm::radians(q.yaw_deg), a = glm::radians(q.tilt_x_deg), b = glm::radians(q.tilt_z_deg);
    p -= q.at;
    p = {p.x * std::cos(y) - p.z * std::sin(y), p.y, p.x * std::sin(y) + p.z * std::cos(y)};
    p = {p.x * std::cos(b) + p.y * std::sin(b), -p.x * std::sin(b) + p.y * std::cos(b), p.z};
    p = {p.x, p.y * std::cos(a) + p.z * std::sin(a), -p.y * std::sin(a) + p.z * std::cos(a)};
    return p;
}

// A heightfield n x n over a square of side `size`: per-vertex relief in
// [-amp, amp] (a fixed hash), finer than the sample spacing.
InputMesh rough_ground(float size, int n, double amp) {
    InputMesh m = plane(size, n);
    for (size_t v = 0; v < m.positions.size(); ++v) {
        uint32_t h = uint32_t(v) * 2654435761u;
        h ^= h >> 13, h *= 0x5bd1e995u, h ^= h >> 15;
        m.positions[v].y += float(amp * (2.0 * (h & 0xffffff) / double(0xffffff) - 1.0));
    }
    return m;
}

struct Poured {
    std::vector<plugin::cover::CoveredSurface> surfaces;
    plugin::cover::CoverSettings cs;
    double spacing = 0, poured = 0;
    plugin::cover::Settled settled;
    std::vector<double> cap;  // per fine vertex (global): clearance above it (m, y of the first surface above)
};

constexpr double kTableHalf = 0.2, kTableHeight = 0.25;

// Pours `kg` of loose snow on the vertex nearest the posed point `local` and settles it.
Poured pour(Host host, const Pose& q, double repose, double kg, glm::dvec3 local) {
    Poured r;
    r.cs = settling_settings(0.04, 0.02);
    r.cs.repose_deg = repose;
    r.cs.far_spacing = r.cs.sample_spacing;  // the whole ground at the spacing (no grading)
    std::vector<InputMesh> scene;
    scene.push_back(host == Host::rough ? rough_ground(1.6f, 160, 0.003) : plane(1.6f, 16));
    if (host == Host::table) scene.push_back(box({-kTableHalf, 0, -kTableHalf}, {kTableHalf, kTableHeight, kTableHalf}, "table", 2));
    for (auto& m : scene) {
        for (auto& p : m.positions) p = glm::vec3(posed(q, p));
        m = finish(std::move(m), m.name.c_str(), m.object_id);
    }
    double scale = 0;
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& m : scene)
        for (const auto& p : m.positions) lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
    scale = glm::length(hi - lo);
    r.surfaces = plugin::cover::resample_targets(scene, r.cs, r.spacing);
    plugin::core::RayScene rays;
    plugin::cover::build_occluder_scene(rays, r.surfaces, scene);
    plugin::cover::compute_exposure(r.surfaces, rays, r.cs, scale, nullptr);
    const glm::dvec3 at = posed(q, local);
    size_t best_s = 0, best_v = 0;
    double best = 1e300;
    for (size_t si = 0; si < r.surfaces.size(); ++si)
        for (size_t v = 0; v < r.surfaces[si].positions.size(); ++v) {
            const double d = glm::length(glm::dvec3(r.surfaces[si].positions[v]) - at);
            if (r.surfaces[si].support[v].y > 0.8 && d < best) best = d, best_s = si, best_v = v;
        }
    std::vector<std::vector<double>> loose(r.surfaces.size());
    for (size_t si = 0; si < r.surfaces.size(); ++si) loose[si].assign(r.surfaces[si].positions.size(), 0.0);
    loose[best_s][best_v] = kg;
    r.poured = kg;
    r.settled = plugin::cover::settle_loose_snow(r.surfaces, rays, r.cs, r.spacing, scale, loose, nullptr);
    const float lift = float(1e-5 * scale);
    for (const auto& c : r.surfaces)
        for (const auto& q : c.positions) r.cap.push_back(plugin::cover::clearance_above(rays, q, lift));
    return r;
}

void expect_at_repose(Host host, const char* what) {
    constexpr double kTol = 0.005;
    const Pose poses[] = {{"level, origin", {0, 0, 0}, 0, 0, 0},
                          {"level, 1e4 m", {1e4, 30, -1e4}, 0, 0, 0},
                          {"tilted about x, origin", {0, 0, 0}, 25, 0, 30},
                          {"tilted 15 deg about x, 1e4 m", {-1e4, 10, 1e4}, 15, 0, 30},
                          {"tilted about z, origin", {0, 0, 0}, 0, 25, 30},
                          {"tilted about z, unturned, 1e4 m", {1e4, -20, 1e4}, 0, 25, 0}};
    for (double repose : {30.0, 38.0, 45.0})
        for (Pose q : poses) {
            // The host still holds (tilt < repose - 5).
            q.tilt_x_deg = std::min(q.tilt_x_deg, repose - 10), q.tilt_z_deg = std::min(q.tilt_z_deg, repose - 10);
            SCOPED_TRACE(std::string(what) + ", " + q.name + " (tilt x " + std::to_string(q.tilt_x_deg) + ", z " +
                         std::to_string(q.tilt_z_deg) + "), repose " + std::to_string(repose));
            const double s = std::tan(glm::radians(repose)), density = settling_settings(0.04, 0.02).density;
            // Flat and rough: a cone of base radius 0.2 m. Table: twice what its top holds as a
            // square pyramid at repose (4 s b^3 / 3), so half of it spills over the rim.
            const double kg = host == Host::table ? 2 * density * 4 * s * std::pow(kTableHalf, 3) / 3
                                                  : density * common::kPi * std::pow(0.2, 3) * s / 3;
            const glm::dvec3 local = host == Host::table ? glm::dvec3(0, kTableHeight, 0) : glm::dvec3(0);
            Poured r = pour(host, q, repose, kg, local);
            double on = 0;
            for (const auto& c : r.surfaces) on += plugin::cover::surface_mass(c, c.thickness, r.cs.density);
            EXPECT_NEAR(on + r.settled.left_kg, r.poured, 1e-9 * r.poured) << "mass conserved";
            const auto g = plugin::cover::build_clusters(r.surfaces, plugin::cover::retention_radius(r.cs, r.spacing));
            std::vector<std::vector<double>> fixed(r.surfaces.size());
            for (size_t si = 0; si < r.surfaces.size(); ++si) fixed[si].assign(r.surfaces[si].positions.size(), 0.0);
            // The settler's smallest move (settle.cpp): a thousandth of the spacing over a spacing^2 vertex.
            const double min_move = std::max(1e-12 * kg, 1e-3 * std::pow(r.spacing, 3) * r.cs.density);
            const NodeTops t = node_tops(g, r.surfaces, fixed, repose, r.cs.density, &r.cap, min_move);
            const ReposeState st = repose_state(g, t, repose, kTol, min_move);
            EXPECT_GT(st.checked, 50u);
            const char* names[] = {"free", "shedding", "holding", "sheltered", "buried"};
            auto describe = [&](uint32_t i) {
                std::ostringstream o;
                const glm::dvec3 d = unposed(q, t.p[i]);
                o << "[" << i << " " << names[int(t.cls[i])] << " at " << d.x << "," << d.y << "," << d.z << " up "
                  << g.support[i].y << " top " << t.top[i] - q.at.y << " loose " << t.loose_depth[i] << " cap-top "
                  << r.cap[g.rep[i]] - t.top[i] << " members " << g.member_start[i + 1] - g.member_start[i] << "]";
                return o.str();
            };
            std::string msg;
            for (size_t e = 0; e < std::min<size_t>(4, st.above_edges.size()); ++e)
                msg += "\n  edge " + describe(st.above_edges[e].first) + " -> " + describe(st.above_edges[e].second);
            EXPECT_EQ(st.above, 0u) << "worst excess above the repose line " << st.worst << " m" << msg;
            msg.clear();
            for (size_t e = 0; e < std::min<size_t>(3, st.steep.size()); ++e)
                msg += "\n  tri " + describe(st.steep[e][0]) + " " + describe(st.steep[e][1]) + " " + describe(st.steep[e][2]);
            EXPECT_EQ(st.steep_triangles, 0u) << "steepest loose-snow triangle " << glm::degrees(std::atan(st.worst_gradient))
                                              << " deg against repose " << repose << msg;
            // The flank: node triangles with loose snow deeper than a quarter of the deepest,
            // more than 3 spacings from the deepest node (the apex).
            double deepest = 0;
            uint32_t apex = 0;
            for (uint32_t i = 0; i < g.size(); ++i)
                if (t.rests(i) && t.loose_depth[i] > deepest) deepest = t.loose_depth[i], apex = i;
            std::vector<double> flank;
            for (size_t f = 0; f + 2 < g.tris.size(); f += 3) {
                const uint32_t* n = &g.tris[f];
                bool on_flank = true;
                for (int i = 0; i < 3; ++i) {
                    const glm::dvec3 d = t.p[n[i]] - t.p[apex];
                    on_flank &= t.rests(n[i]) && t.loose_depth[n[i]] > 0.25 * deepest &&
                                std::hypot(d.x, d.z) > 3 * r.spacing;
                }
                if (!on_flank) continue;
                const glm::dvec3 &p0 = t.p[n[0]], &p1 = t.p[n[1]], &p2 = t.p[n[2]];
                const double e1x = p1.x - p0.x, e1z = p1.z - p0.z, e2x = p2.x - p0.x, e2z = p2.z - p0.z;
                const double det = e1x * e2z - e1z * e2x;
                if (!(std::abs(det) > 1e-12)) continue;
                const double d1 = t.top[n[1]] - t.top[n[0]], d2 = t.top[n[2]] - t.top[n[0]];
                flank.push_back(glm::degrees(std::atan(std::hypot((d1 * e2z - e1z * d2) / det, (e1x * d2 - e2x * d1) / det))));
            }
            ASSERT_GT(flank.size(), 30u) << "a pile with a flank";
            std::nth_element(flank.begin(), flank.begin() + flank.size() / 2, flank.end());
            EXPECT_NEAR(flank[flank.size() / 2], repose, 1.5) << "median flank angle of " << flank.size() << " triangles";
        }
}

}  // namespace

TEST(CoverRepose, PileOnAFlatPatchStandsAtRepose) { expect_at_repose(Host::flat, "flat patch"); }
TEST(CoverRepose, PileSpillingOffATableStandsAtRepose) { expect_at_repose(Host::table, "table"); }
TEST(CoverRepose, PileOnARoughHostStandsAtRepose) { expect_at_repose(Host::rough, "rough heightfield"); }
