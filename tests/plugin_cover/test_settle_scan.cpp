// Settling on a scanned-like surface (the Stanford Dragon failure, issue 5):
// a mesh much finer than the sample spacing, with scan noise, so that
// holding and shedding vertices are mottled at the scale of single vertices
// and the surface is full of tiny pits. Snow slides off a 60-degree face onto
// the noisy ground below it.
//
// Bounds, derived (see test_repose.cpp for the pile bound):
//   * The slid volume per metre of the face's foot is V = h0 * run * (1 - dusting);
//     resting at the repose slope s against the face on flat ground its height
//     is sqrt(2 s V) (on ground falling away, less: the bound is conservative).
//     The pits are at most 2 * noise deep (a vertex at -noise between
//     neighbours at +noise); they fill. So no vertex may stand deeper than
//     h0 + sqrt(2 s V) + s * spacing + 2 * noise.  (The old settler left
//     single vertices metres deep here: a spike on a vertex whose triangles
//     all touch a shedding vertex, which no rule could relax.)
//   * The stable state itself: a holding vertex carrying slid snow stands no
//     higher than a holding neighbour's snow top plus tan(repose) times their
//     horizontal distance (1 + 0.5 % relaxation tolerance), plus tan(repose)
//     times the settling patch's diameter (a spacing), or it has no slid
//     snow left to give (its own deposit is fixed and may stand steeper), up to the
//     smallest move the settler makes: m0 = 1e-3 spacing of depth over a
//     spacing^2 vertex, which shared between vertices of horizontal areas
//     a_v, a_w leaves an excess of at most m0 (1 / a_v + 1 / a_w) in depth.
//   * Mass: retained + lost = deposited to 1e-9 relative.
#include "cover_scenes.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

namespace {

constexpr double kH0 = 0.04, kNoise = 0.004, kRun = 0.25, kFaceDeg = 60, kGroundDeg = 40;

// A heightfield over [-0.5, 0.5]^2, n x n quads: for x < 0 ground falling
// away from the face at 40 degrees (so that the noise tips single vertices
// past repose - 5 deg, as on the dragon's flanks), a 60-degree face rising
// over x in [0, run], a flat top beyond; every vertex displaced by uniform
// noise in [-noise, noise] (a fixed hash).
InputMesh noisy_step(int n) {
    InputMesh m;
    const double s = std::tan(kFaceDeg * snowfx::common::kPi / 180.0);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = -0.5 + double(i) / n, z = -0.5 + double(j) / n;
            double y = s * std::clamp(x, 0.0, kRun) + std::tan(kGroundDeg * snowfx::common::kPi / 180.0) * std::min(x, 0.0);
            uint32_t h = uint32_t(i * 73856093u) ^ uint32_t(j * 19349663u);
            h ^= h >> 13, h *= 0x5bd1e995u, h ^= h >> 15;
            y += kNoise * (2.0 * (h & 0xffffff) / double(0xffffff) - 1.0);
            m.positions.push_back({float(x), float(y), float(z)});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
        }
    return finish(std::move(m), "scan", 1);
}

}  // namespace

TEST(CoverSettleScan, NoSpikeOnAFineNoisySurface) {
    const double spacing = 0.03;  // coarser than the 6.7 mm mesh, as on the dragon
    std::vector<InputMesh> scene = {noisy_step(150)};
    const CoverSettings cs = settling_settings(kH0, spacing);
    auto cov = compute_coverage(scene, cs, nullptr);
    ASSERT_EQ(cov.surfaces.size(), 1u);
    const auto& c = cov.surfaces[0];
    EXPECT_NEAR(cov.mass_on_targets_kg() + cov.mass_left_kg, cov.mass_deposited_kg, 1e-9 * cov.mass_deposited_kg);

    const double s = std::tan(cs.repose_deg * snowfx::common::kPi / 180.0);
    const double V = kH0 * kRun * (1 - cs.dusting);
    const double bound = kH0 + std::sqrt(2 * s * V) + s * spacing + 2 * kNoise;
    const double cos_hold = std::cos((cs.repose_deg - 5) * snowfx::common::kPi / 180.0);
    double deepest = 0, slid_on_ground = 0;
    size_t holding = 0, shedding = 0;
    for (size_t v = 0; v < c.positions.size(); ++v) {
        const bool holds = c.support[v].y >= cos_hold;
        (holds ? holding : shedding) += c.positions[v].x < 0;
        const double vertical = c.thickness[v] / std::max(double(c.support[v].y), 0.2);
        deepest = std::max(deepest, vertical);
        // Below the face's middle: the ground and the foot of the face the pile leans on.
        if (c.positions[v].x < 0.5 * kRun) slid_on_ground += std::max(0.0, c.thickness[v] - c.deposit[v]) * c.area[v] * cs.density;
    }
    // The input really is mottled: many ground vertices are steeper than repose - 5 deg.
    EXPECT_GT(shedding, holding / 100) << "the noise makes single shedding vertices in the ground";
    EXPECT_LE(deepest, bound) << "no vertex deeper than the pile bound";
    EXPECT_GT(slid_on_ground, 0.5 * V * cs.density) << "the slid snow comes to rest at the foot of the face";

    // The stable state, on every edge between holding vertices.
    std::vector<std::vector<uint32_t>> nb(c.positions.size());
    for (size_t f = 0; f + 2 < c.indices.size(); f += 3)
        for (int e = 0; e < 3; ++e) nb[c.indices[f + e]].push_back(c.indices[f + (e + 1) % 3]);
    auto top = [&](size_t v) { return c.positions[v].y + c.thickness[v] / c.support[v].y; };
    size_t checked = 0, unstable = 0;
    double worst = 0;
    for (size_t v = 0; v < c.positions.size(); ++v) {
        if (c.support[v].y < cos_hold || !(c.thickness[v] > c.deposit[v])) continue;
        const double loose = (c.thickness[v] - c.deposit[v]) / c.support[v].y;  // vertical depth of slid snow
        for (uint32_t w : nb[v]) {
            if (c.support[w].y < cos_hold) continue;
            const glm::vec3 d = c.positions[w] - c.positions[v];
            const double dist = std::hypot(d.x, d.z);
            const double excess = top(v) - top(w) - s * dist * 1.005;
            const double a_v = c.area[v] * c.support[v].y, a_w = c.area[w] * c.support[w].y;
            // The settler moves snow between patches of radius r (retention_radius,
            // cluster_graph.h: 2 cm here) and spreads a patch's loose snow evenly
            // over its vertices, so on the mesh's finer edges the top may stand
            // above the repose line by up to tan(repose) * 2 r, on top of its
            // smallest move; the bound kept is the tighter tan(repose) * spacing.
            const double tolerance = 1e-3 * spacing * spacing * spacing * (1 / a_v + 1 / a_w) + s * spacing;
            // Only loose snow moves: a fixed layer (the vertex's own deposit) may stand steeper.
            const double movable = std::min(excess, loose);
            ++checked;
            worst = std::max(worst, movable - tolerance);
            unstable += movable > tolerance;
        }
    }
    EXPECT_GT(checked, 100u);
    EXPECT_EQ(unstable, 0u) << "worst excess above the repose line, beyond the tolerance: " << worst << " m";

    auto again = compute_coverage(scene, cs, nullptr);
    EXPECT_EQ(again.surfaces[0].thickness, c.thickness) << "deterministic";
}
