// Deployment, step 1: the covered surface of every target, welded, cleared
// of zero-area triangles and resampled finely enough that occlusion penumbrae
// are resolved (graded on a target that reaches far beyond the others,
// grading.h), with its paint mask read and feathered.
#include "core/mesh.h"
#include "cover/coverage.h"
#include "cover/grading.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

namespace snowfx::plugin::cover {
namespace {

// Mask per input vertex: 1 component (0..1) or a colour (max channel, so
// only black means no snow). Absent: everything gets snow.
std::vector<float> read_mask(const InputMesh& m) {
    const auto* a = m.attribute("mask");
    if (!a) return std::vector<float>(m.positions.size(), 1.0f);
    const std::string where = "mesh '" + m.name + "': attribute 'mask'";
    if (a->components != 1 && a->components != 3)
        throw InvalidArgument(where + ": expected 1 or 3 components, got " + std::to_string(a->components));
    if (a->data.size() != m.positions.size() * a->components)
        throw InvalidArgument(where + ": expected " + std::to_string(m.positions.size() * a->components) +
                              " values (one per vertex), got " + std::to_string(a->data.size()));
    std::vector<float> out(m.positions.size());
    for (size_t v = 0; v < out.size(); ++v) {
        float x = a->data[v * a->components];
        for (uint32_t c = 1; c < a->components; ++c) x = std::max(x, a->data[v * a->components + c]);
        if (!std::isfinite(x)) throw InvalidArgument(where + ": value " + std::to_string(v) + " is not finite");
        out[v] = std::clamp(x, 0.0f, 1.0f);
    }
    return out;
}

// Tent-kernel blur of the mask over the surface's vertices within `radius`
// (Euclidean): deep inside a black region (farther than radius from any
// snow) the result stays exactly 0.
std::vector<float> feather(const std::vector<glm::vec3>& p, const std::vector<float>& mask,
                           const std::vector<double>& area, double radius) {
    if (!(radius > 0)) return mask;
    auto cell_of = [&](const glm::vec3& q) {
        return glm::ivec3(glm::floor(glm::dvec3(q) / radius));
    };
    auto key = [](glm::ivec3 c) {
        return (uint64_t(uint32_t(c.x) & 0x1fffff) << 42) | (uint64_t(uint32_t(c.y) & 0x1fffff) << 21) |
               uint64_t(uint32_t(c.z) & 0x1fffff);
    };
    std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
    for (uint32_t i = 0; i < p.size(); ++i) grid[key(cell_of(p[i]))].push_back(i);
    std::vector<float> out(p.size());
    for (size_t i = 0; i < p.size(); ++i) {
        glm::ivec3 c = cell_of(p[i]);
        double sw = 0, sm = 0;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto it = grid.find(key(c + glm::ivec3(dx, dy, dz)));
                    if (it == grid.end()) continue;
                    for (uint32_t j : it->second) {
                        double d = glm::length(glm::dvec3(p[i]) - glm::dvec3(p[j]));
                        if (d >= radius) continue;
                        double w = (1.0 - d / radius) * std::max(area[j], 1e-30);
                        sw += w, sm += w * mask[j];
                    }
                }
        out[i] = sw > 0 ? float(sm / sw) : mask[i];
    }
    return out;
}

}  // namespace

// What one covered-surface sample costs through a render: the resampled mesh
// and its channels, the subdivision's edge map, the occlusion BVH, the
// closed output mesh, the host's copy and BVH of it: measured 990 B at 1M
// samples (docs/reliability.md).
constexpr double kBytesPerSample = 1000;

std::vector<CoveredSurface> resample_targets(const std::vector<InputMesh>& meshes, const CoverSettings& s,
                                             double& spacing_used, const Context* ctx) {
    // Welded, repaired targets (zero-area triangles would make zero-area snow faces).
    std::vector<core::TriMesh> tms;
    std::vector<const InputMesh*> src;
    glm::dvec3 lo(1e300), hi(-1e300);
    double total_area = 0;
    for (const auto& m : meshes) {
        if (!(m.flags & SNOWFX_MESH_TARGET)) continue;
        core::TriMesh tm;
        tm.positions = m.positions;
        tm.indices = m.indices;
        tm.channels.push_back(read_mask(m));
        if (tm.indices.size() < 3) continue;
        core::weld_exact(tm);
        core::repair_degenerate(tm);
        for (const auto& q : tm.positions) lo = glm::min(lo, glm::dvec3(q)), hi = glm::max(hi, glm::dvec3(q));
        for (size_t f = 0; f + 2 < tm.indices.size(); f += 3) {
            glm::dvec3 a = tm.positions[tm.indices[f]], b = tm.positions[tm.indices[f + 1]], c = tm.positions[tm.indices[f + 2]];
            total_area += 0.5 * glm::length(glm::cross(b - a, c - a));
        }
        tms.push_back(std::move(tm));
        src.push_back(&m);
    }
    std::vector<CoveredSurface> out;
    if (tms.empty()) return out;
    const size_t budget = size_t(std::max<int64_t>(s.max_samples, 3));
    double spacing = s.sample_spacing > 0 ? s.sample_spacing : glm::length(hi - lo) / 256.0;
    // Respect the vertex budget: an equilateral mesh of edge L has about 2.3 A / L^2 vertices.
    // With several targets the graded estimate below decides (a large ground
    // round a statue is mostly sampled at far_spacing: its whole area at the
    // fine spacing would coarsen the statue for nothing).
    if (tms.size() == 1) spacing = std::max(spacing, std::sqrt(2.3 * total_area / double(budget)));
    // Grading (grading.h): the margin around the other targets' footprint that
    // keeps the fine spacing covers their penumbra and the pile they shed.
    const glm::dvec3 up = -s.fall_direction;
    double h_lo = 1e300, h_hi = -1e300;
    for (const auto& tm : tms)
        for (const auto& q : tm.positions) h_lo = std::min(h_lo, glm::dot(glm::dvec3(q), up)), h_hi = std::max(h_hi, glm::dot(glm::dvec3(q), up));
    std::vector<SpacingField> fields(tms.size());
    for (int attempt = 0; attempt < 4; ++attempt) {
        const double far = s.far_spacing > 0 ? s.far_spacing : 16 * spacing;
        const double margin = 4 * s.depth + (h_hi - h_lo) * std::tan(glm::radians(std::min(s.spread_deg, 80.0))) + 2 * spacing;
        double estimate = 0;
        for (size_t i = 0; i < tms.size(); ++i) {
            std::vector<const core::TriMesh*> others;
            for (size_t j = 0; j < tms.size(); ++j)
                if (j != i) others.push_back(&tms[j]);
            fields[i] = graded_spacing(tms[i], others, s.fall_direction, spacing, far, margin);
            estimate += fields[i].estimated_vertices;
        }
        if (estimate <= double(budget)) break;
        spacing *= std::sqrt(estimate / double(budget));  // the budget binds: coarser everywhere
    }
    spacing_used = spacing;
    // Memory before allocating (docs/reliability.md): the new vertices the graded spacing gives.
    double samples = 0;
    for (size_t i = 0; i < tms.size(); ++i)
        samples += std::min(double(budget), double(tms[i].positions.size()) + fields[i].estimated_vertices);
    char what[96];
    std::snprintf(what, sizeof what, "%.0f covered-surface samples (at %.3g m spacing)", samples, spacing);
    require_memory(ctx, s.sample_spacing > 0 && s.sample_spacing >= spacing ? "sample_spacing" : "max_samples",
                   samples * kBytesPerSample, what);

    out.resize(tms.size());
    for (size_t i = 0; i < tms.size(); ++i) {
        core::TriMesh& tm = tms[i];
        const InputMesh& m = *src[i];
        if (fields[i].max_edge) core::refine_longest_edge(tm, fields[i].max_edge, budget);
        else core::subdivide_to_edge_length(tm, float(spacing), budget, [ctx] {
            if (ctx) ctx->check_cancel();
        });
        CoveredSurface& c = out[i];
        c.name = m.name;
        c.object_id = m.object_id;
        c.positions = std::move(tm.positions);
        c.indices = std::move(tm.indices);
        c.normals = core::vertex_normals(c.positions, c.indices);
        c.area = core::vertex_areas(c.positions, c.indices);
        c.support.assign(c.positions.size(), glm::vec3(0));
        std::vector<float> best_y(c.positions.size(), -2.0f);
        for (size_t f = 0; f + 2 < c.indices.size(); f += 3) {
            const uint32_t* t = &c.indices[f];
            glm::vec3 n = glm::cross(c.positions[t[1]] - c.positions[t[0]], c.positions[t[2]] - c.positions[t[0]]);
            float len = glm::length(n);
            if (!(len > 0)) continue;
            n /= len;
            for (int k = 0; k < 3; ++k)
                if (n.y > best_y[t[k]]) best_y[t[k]] = n.y, c.support[t[k]] = n;
        }
        c.mask = feather(c.positions, tm.channels[0], c.area, s.mask_feather);
        const size_t n = c.positions.size();
        c.exposure.assign(n, 0.0f);
        c.deposit.assign(n, 0.0);
        c.thickness.assign(n, 0.0);
    }
    return out;
}

double surface_mass(const CoveredSurface& c, const std::vector<double>& t, double density) {
    double m = 0;
    for (size_t i = 0; i < t.size(); ++i) m += t[i] * c.area[i];
    return m * density;
}

}  // namespace snowfx::plugin::cover
