// Coherence of the cover at its depth scale (issue 25, docs/cover.md
// "Speckle: the measure the tests make"): on a host's steep faces the snow
// lies in patches about the depth across or more, or not at all; it is not a
// salt-and-pepper of flecks, one per up-facing facet of a scan's fine relief.
//
// The measure, on the cover mesh's top (the triangles whose three vertices
// carry more snow than the generator's mesh threshold, 1 % of the depth):
//   * split it into pieces: triangles joined where they touch (an edge or a
//     corner: two triangles meeting at a corner are not isolated);
//   * a fleck is a piece smaller than the depth across: area < depth^2;
//   * it counts where the host, seen at the depth scale (the area-weighted
//     normal of the host within about a depth), is steeper than the repose
//     angle but faces up (snow falls on it): there a fleck is what the eye
//     reads as grey speckle;
//   * speckle = flecks per square metre of such steep host;
//   * with it, the outline of the pieces of at least depth^2 on steep host
//     (their triangles' edges no other covered triangle shares), reported
//     against disks of the same areas (1 for disks) and bounded on the
//     dragon (below: outline_bound).
// Real snow leaves none: a layer h deep holds on a steep face only where a
// ledge or hollow about h across seats it (a pile w wide stands at most
// (w / 2) tan(repose) high, so a piece 1-2 cm thick needs a seat 2-3 cm
// across). Bound: at most one fleck per (5 depth)^2 of steep host (one
// stray fleck on a flank of the dragon's coil, 20 cm across at 4 cm: a stray
// bit of snow; several on one face read as a texture), i.e. 1 / (25 depth^2)
// per m^2 = 25 m^-2 at 4 cm.
#include "scene_dragon.h"
#include "cover_scenes.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <unordered_map>

using namespace snowfx;
using namespace snowfx::test;
using plugin::cover::CoverSettings;
using plugin::cover::compute_coverage;

namespace {

struct Speckle {
    double steep_area_m2 = 0;
    int flecks = 0;
    int components = 0;
    double top_area_m2 = 0, top_covered_m2 = 0;  // host at the depth scale within repose - 5 deg of level, and its covered part
    // Outlines of the patches (pieces of at least depth^2) on steep host: their
    // summed length against that of disks of the same areas (1 for disks).
    double outline_m = 0, disk_outline_m = 0, patch_area_m2 = 0;
    int patches = 0;
    double raggedness() const { return disk_outline_m > 0 ? outline_m / disk_outline_m : 0; }
    // The outline against 4 A / depth, the most a union of disks of radius
    // depth / 2 can have (the bound below).
    double outline_per_bound(double depth) const { return patch_area_m2 > 0 ? outline_m / (4 * patch_area_m2 / depth) : 0; }
    double per_m2() const { return steep_area_m2 > 0 ? flecks / steep_area_m2 : 0; }
};

// Host normals at the depth scale: area-weighted face normals summed in cubic
// cells of half a depth, then over each cell's 3 x 3 x 3 neighbourhood (a
// window about 1.5 depth across). Where the sum nearly cancels (a fin thinner
// than the window) the slope is undefined and the cell does not count.
class DepthScaleNormals {
public:
    DepthScaleNormals(const plugin::cover::CoveredSurface& c, double depth) : cell_(0.5 * depth) {
        for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
            const glm::dvec3 a = c.positions[c.indices[f]], b = c.positions[c.indices[f + 1]],
                             d = c.positions[c.indices[f + 2]];
            const glm::dvec3 n2 = glm::cross(b - a, d - a);  // 2 x area x normal
            auto& s = sums_[key((a + b + d) / 3.0)];
            s.n += n2, s.area += glm::length(n2);
        }
    }
    // Cosine of the slope at p, or NaN where undefined.
    double cos_slope(glm::dvec3 p) const {
        const glm::ivec3 k = cell(p);
        glm::dvec3 n(0);
        double area = 0;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto it = sums_.find(pack(k + glm::ivec3(dx, dy, dz)));
                    if (it != sums_.end()) n += it->second.n, area += it->second.area;
                }
        const double len = glm::length(n);
        if (!(len > 0.3 * area)) return std::nan("");
        return n.y / len;
    }

private:
    struct Sum {
        glm::dvec3 n{0};
        double area = 0;
    };
    glm::ivec3 cell(glm::dvec3 p) const { return glm::ivec3(glm::floor(p / cell_)); }
    static uint64_t pack(glm::ivec3 k) {
        return (uint64_t(uint32_t(k.x) & 0x1fffff) << 42) | (uint64_t(uint32_t(k.y) & 0x1fffff) << 21) |
               uint64_t(uint32_t(k.z) & 0x1fffff);
    }
    uint64_t key(glm::dvec3 p) const { return pack(cell(p)); }
    double cell_;
    std::unordered_map<uint64_t, Sum> sums_;
};

Speckle measure_speckle(const plugin::cover::CoveredSurface& c, const CoverSettings& s) {
    const double min_thickness = 1e-2 * s.depth;  // cover_generator.cpp's mesh threshold
    const double cos_repose = std::cos(s.repose_deg * snowfx::common::kPi / 180.0);
    const double cos_top = std::cos((s.repose_deg - 5) * snowfx::common::kPi / 180.0);
    const DepthScaleNormals host(c, s.depth);
    const size_t nf = c.indices.size() / 3;
    auto centroid = [&](size_t f) {
        return (glm::dvec3(c.positions[c.indices[3 * f]]) + glm::dvec3(c.positions[c.indices[3 * f + 1]]) +
                glm::dvec3(c.positions[c.indices[3 * f + 2]])) / 3.0;
    };
    auto area = [&](size_t f) {
        const glm::dvec3 a = c.positions[c.indices[3 * f]], b = c.positions[c.indices[3 * f + 1]],
                         d = c.positions[c.indices[3 * f + 2]];
        return 0.5 * glm::length(glm::cross(b - a, d - a));
    };
    auto steep = [&](glm::dvec3 p) {
        const double cs = host.cos_slope(p);
        return cs > 0 && cs < cos_repose;  // up-facing and steeper than repose; NaN (undefined) is not
    };
    Speckle out;
    std::vector<uint32_t> parent(nf);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::vector<char> covered(nf, 0);
    std::unordered_map<uint32_t, uint32_t> vertex_face;  // a covered triangle on each vertex
    for (size_t f = 0; f < nf; ++f) {
        const uint32_t* t = &c.indices[3 * f];
        const glm::dvec3 mid = centroid(f);
        if (steep(mid)) out.steep_area_m2 += area(f);
        covered[f] = c.thickness[t[0]] > min_thickness && c.thickness[t[1]] > min_thickness &&
                     c.thickness[t[2]] > min_thickness;
        if (host.cos_slope(mid) > cos_top) {
            out.top_area_m2 += area(f);
            if (covered[f]) out.top_covered_m2 += area(f);
        }
        if (!covered[f]) continue;
        for (int k = 0; k < 3; ++k) {
            auto [it, fresh] = vertex_face.emplace(t[k], uint32_t(f));
            if (!fresh) parent[find(uint32_t(f))] = find(it->second);
        }
    }
    std::unordered_map<uint32_t, std::pair<double, glm::dvec3>> comp;  // root -> area, area x centroid
    for (size_t f = 0; f < nf; ++f)
        if (covered[f]) {
            auto& [a, m] = comp[find(uint32_t(f))];
            const double af = area(f);
            a += af, m += af * centroid(f);
        }
    out.components = int(comp.size());
    // Each piece's outline: the edges of its triangles that no other covered triangle shares.
    std::unordered_map<uint64_t, std::pair<int, uint32_t>> edges;  // (a, b) -> uses, a face
    for (size_t f = 0; f < nf; ++f) {
        if (!covered[f]) continue;
        for (int k = 0; k < 3; ++k) {
            uint32_t a = c.indices[3 * f + k], b = c.indices[3 * f + (k + 1) % 3];
            if (a > b) std::swap(a, b);
            auto& e = edges[(uint64_t(a) << 32) | b];
            ++e.first, e.second = uint32_t(f);
        }
    }
    std::unordered_map<uint32_t, double> outline;
    for (const auto& [key, e] : edges)
        if (e.first == 1)
            outline[find(e.second)] += glm::length(glm::dvec3(c.positions[key >> 32]) - glm::dvec3(c.positions[key & 0xffffffffu]));
    for (const auto& [root, am] : comp) {
        if (!steep(am.second / am.first)) continue;
        if (am.first < s.depth * s.depth) {
            ++out.flecks;
        } else {
            ++out.patches;
            out.outline_m += outline[root];
            out.disk_outline_m += 2 * std::sqrt(snowfx::common::kPi * am.first);
            out.patch_area_m2 += am.first;
        }
    }
    return out;
}

// Deterministic multi-scale relief: sums of plane waves with wavelengths of
// 8, 16 and 32 mm (all finer than the 4 cm depth) in 3 fixed directions each,
// amplitude a tenth of the wavelength (facets tilt by up to ~30 degrees, so on
// a 60-degree flank some face up at 30: the scan's holding facets).
double relief(glm::dvec3 p) {
    double h = 0;
    int k = 0;
    for (double lambda : {0.008, 0.016, 0.032})
        for (int d = 0; d < 3; ++d, ++k) {
            const glm::dvec3 dir = glm::normalize(glm::dvec3(std::sin(1.7 * k + 0.3), std::cos(2.3 * k), std::sin(0.9 * k + 1.1)));
            h += 0.1 * lambda / 3.0 * std::sin(2 * snowfx::common::kPi * glm::dot(dir, p) / lambda + 1.3 * k);
        }
    return h;
}

// A cube-sphere of radius r (n x n quads per face, ~r/n*1.6 m edges), its
// surface displaced radially by relief(), centred at `centre`.
InputMesh rough_sphere(double r, int n, glm::dvec3 centre) {
    InputMesh m;
    for (int face = 0; face < 6; ++face) {
        const int axis = face / 2;
        const double sign = face % 2 ? -1 : 1;
        const uint32_t base = uint32_t(m.positions.size());
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const double u = -1 + 2.0 * i / n, v = -1 + 2.0 * j / n;
                glm::dvec3 q;
                q[axis] = sign, q[(axis + 1) % 3] = u * sign, q[(axis + 2) % 3] = v;
                const glm::dvec3 dir = glm::normalize(q);
                m.positions.push_back(glm::vec3(centre + dir * (r + relief(dir * r))));
            }
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                uint32_t a = base + j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
                m.indices.insert(m.indices.end(), {a, b, c, b, d, c});
            }
    }
    // Weld the cube's seams (the resampler welds too; this keeps the normals smooth there).
    std::unordered_map<uint64_t, uint32_t> weld;
    std::vector<uint32_t> remap(m.positions.size());
    std::vector<glm::vec3> kept;
    for (size_t v = 0; v < m.positions.size(); ++v) {
        const glm::dvec3 d = glm::normalize(glm::dvec3(m.positions[v]) - centre);
        const glm::ivec3 k = glm::ivec3(glm::round(d * 1e5));
        const uint64_t key = (uint64_t(uint32_t(k.x) & 0x1fffff) << 42) | (uint64_t(uint32_t(k.y) & 0x1fffff) << 21) |
                             uint64_t(uint32_t(k.z) & 0x1fffff);
        auto [it, fresh] = weld.emplace(key, uint32_t(kept.size()));
        if (fresh) kept.push_back(m.positions[v]);
        remap[v] = it->second;
    }
    for (auto& i : m.indices) i = remap[i];
    m.positions = std::move(kept);
    return finish(std::move(m), "sphere", 1);
}

// A rough slab: an n x n grid of side `size` tilted `deg` about the horizontal
// axis at azimuth `az_deg`, displaced along its normal by relief(), centred at `centre`.
InputMesh rough_slope(double size, int n, double deg, double az_deg, glm::dvec3 centre) {
    InputMesh m = plane(float(size), n, 0, "slope", 1);
    const double a = deg * snowfx::common::kPi / 180.0, az = az_deg * snowfx::common::kPi / 180.0;
    const glm::dvec3 t(std::cos(az), 0, std::sin(az)), b(-std::sin(az), 0, std::cos(az));
    const glm::dvec3 e1 = std::cos(a) * t + std::sin(a) * glm::dvec3(0, 1, 0);
    const glm::dvec3 nrm = glm::cross(b, e1) * (glm::cross(b, e1).y > 0 ? 1.0 : -1.0);
    for (auto& p : m.positions) {
        const glm::dvec3 local = double(p.x) * e1 + double(p.z) * b;
        p = glm::vec3(centre + local + nrm * relief(local));
    }
    return finish(std::move(m), "slope", 1);
}

// The shipped scenes' snowfall (scenes/dragon.json): 4 cm at a 12 mm
// spacing; everything else the generator's defaults.
CoverSettings scene_settings() {
    CoverSettings s;
    s.depth = 0.04;
    s.sample_spacing = 0.012;
    return s;
}

void report(const char* what, const Speckle& sp, double depth) {
    std::printf("  %s: %d flecks on %.3f m^2 of steep host = %.1f per m^2 (%d components); tops %.4f of %.4f m^2 covered;"
                " %d patches (%.4f m^2) on steep host, outline %.3f m = %.2f x disks = %.3f x 4A/depth\n",
                what, sp.flecks, sp.steep_area_m2, sp.per_m2(), sp.components, sp.top_covered_m2, sp.top_area_m2, sp.patches,
                sp.patch_area_m2, sp.outline_m, sp.raggedness(), sp.outline_per_bound(depth));
}

}  // namespace

// The bound of the file's header: at most one fleck per (5 depth)^2 of steep host.
double speckle_bound(const CoverSettings& s) { return 1.0 / (25 * s.depth * s.depth); }

// Patches coherent at the depth scale are unions of disks of radius depth/2
// (no part narrower than the depth, no notch sharper). The outline P of such
// a union of area A is at most 2 A / r = 4 A / depth: the sectors from each
// disk's centre to its exposed arcs are disjoint and lie inside it, so
// A >= P r / 2 (a single disk: equality). Drawn on the triangles, a
// curve is replaced by a path along their edges, up to sqrt(2) longer (a
// square grid's worst case, at 45 degrees to it). Bound, as a fraction of
// 4 A / depth: sqrt(2). An outline ragged at the scan's scale passes it by
// the ratio of the depth to that scale.
constexpr double kOutlineBound = 1.4142135623730951;

// A rough sphere (radius 25 cm, mesh 2.6 mm: relief the spacing cannot
// follow, as on a scan) at the origin and far from it, and rough 60- and
// 70-degree slopes at several azimuths, far from the origin too.
TEST(CoverCoherence, RoughHostsShowNoSpeckleOnSteepFaces) {
    const CoverSettings s = scene_settings();
    struct Case {
        std::string name;
        InputMesh mesh;
    };
    std::vector<Case> cases;
    for (glm::dvec3 c : {glm::dvec3(0), glm::dvec3(1e4, 30, -1e4)})
        cases.push_back({"sphere at x=" + std::to_string(c.x), rough_sphere(0.25, 96, c)});
    cases.push_back({"slope 60 az 0", rough_slope(0.8, 300, 60, 0, {0, 0, 0})});
    cases.push_back({"slope 70 az 135 far", rough_slope(0.8, 300, 70, 135, {1e4, -40, -1e4})});
    cases.push_back({"slope 60 az 250 far", rough_slope(0.8, 300, 60, 250, {-1e4, 10, 1e4})});
    cases.push_back({"slope 80 az 320 far", rough_slope(0.8, 300, 80, 320, {-1e4, 5, -1e4})});
    for (const auto& [name, mesh] : cases) {
        SCOPED_TRACE(name);
        const auto cov = compute_coverage({mesh}, s, nullptr);
        const Speckle sp = measure_speckle(cov.surfaces.at(0), s);
        report(name.c_str(), sp, s.depth);
        ASSERT_GT(sp.steep_area_m2, 0.1) << "the host has steep faces";
        EXPECT_LE(sp.per_m2(), speckle_bound(s)) << sp.flecks << " flecks smaller than the depth on steep faces";
    }
}

// The Stanford dragon of scenes/dragon.json (the scan, its transform, the
// ground in the same generator and the scene's parameters).
TEST(CoverCoherence, DragonFlanksShowNoSpeckle) {
    InputMesh dragon;
    std::string why;
    ASSERT_TRUE(scene_dragon(dragon, why)) << why;
    CoverSettings s = scene_settings();
    s.rays = 24, s.spread_deg = 8, s.far_spacing = 0.15;
    const auto cov = compute_coverage({dragon, plane(14, 1, 0, "ground", 1)}, s, nullptr);
    const auto it = std::find_if(cov.surfaces.begin(), cov.surfaces.end(), [](const auto& c) { return c.name == "dragon"; });
    ASSERT_NE(it, cov.surfaces.end());
    const Speckle sp = measure_speckle(*it, s);
    report("dragon", sp, s.depth);
    ASSERT_GT(sp.steep_area_m2, 1.0) << "the dragon has steep flanks";
    EXPECT_LE(sp.per_m2(), speckle_bound(s)) << sp.flecks << " flecks smaller than the depth on the dragon's steep faces";
    ASSERT_GT(sp.patches, 0) << "patches on the dragon's flanks";
    EXPECT_LE(sp.outline_per_bound(s.depth), kOutlineBound)
        << "patch outlines " << sp.outline_m << " m for " << sp.patch_area_m2 << " m^2: ragged finer than the depth";
}

