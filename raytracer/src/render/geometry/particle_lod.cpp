#include "render/geometry/particle_lod.h"
#include "snowfx/common/constants.h"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace snowfx::render {

namespace {

constexpr size_t kMaxHazeDiscs = 1 << 14;  // the haze's population: an even subset of this many

float uniform_scale(const glm::mat4& m) { return glm::length(glm::vec3(m[0])); }

}  // namespace

float prototype_radius(const TriangleMesh& m) {
    float r = 0;
    for (const glm::vec3& p : m.positions) r = std::max(r, glm::length(p));
    return r;
}

LodFrame apply_particle_lod(const FrameGeometry& in, const ParticleView& view) {
    LodFrame out;
    out.geometry.meshes = in.meshes;
    out.geometry.spheres = in.spheres;
    out.geometry.discs = in.discs;
    std::vector<const ParticleMedium*> medium_of(in.instances.size(), nullptr);
    for (const ParticleMedium& m : in.media) {
        if (m.instances >= in.instances.size())
            throw std::runtime_error("particle medium '" + m.name + "': no instance set " + std::to_string(m.instances));
        if (m.prototype_discs.size() != in.instances[m.instances].prototypes.size())
            throw std::runtime_error("particle medium '" + m.name + "': expected one disc per prototype");
        medium_of[m.instances] = &m;
    }
    for (size_t s = 0; s < in.instances.size(); ++s) {
        const InstanceSet& is = in.instances[s];
        const ParticleMedium* pm = medium_of[s];
        if (!pm || !(view.pixel_angle > 0)) {
            out.geometry.instances.push_back(is);
            out.instances_kept += is.prototype_ids.size();
            continue;
        }
        const uint32_t steps = std::max(1u, is.motion_steps);
        const size_t n = is.prototype_ids.size();
        std::vector<float> radius;  // per prototype
        for (const Prototype& p : is.prototypes) radius.push_back(p.mesh ? prototype_radius(*p.mesh) : 0.0f);
        // The haze distance from the mean bounding diameter.
        float haze_distance = std::numeric_limits<float>::infinity();
        if (pm->medium_pixels > 0 && n > 0) {
            double mean = 0;
            for (size_t i = 0; i < n; ++i) mean += 2.0 * radius[is.prototype_ids[i]] * uniform_scale(is.transforms[i * steps]);
            haze_distance = float(mean / double(n) / (pm->medium_pixels * view.pixel_angle));
        }
        InstanceSet kept = is;
        kept.prototype_ids.clear();
        kept.transforms.clear();
        std::map<std::string, size_t> disc_set_of;  // by material
        for (size_t i = 0; i < n; ++i) {
            const uint32_t k = is.prototype_ids[i];
            const glm::mat4* xf = &is.transforms[i * steps];
            const float scale = uniform_scale(xf[0]);
            const float dist = glm::length(glm::vec3(xf[0][3]) - view.eye);
            if (dist > haze_distance) { ++out.instances_in_haze; continue; }
            const float pixels = 2 * radius[k] * scale / (std::max(dist, 1e-6f) * view.pixel_angle);
            if (!(pm->disc_pixels > 0 && pixels < pm->disc_pixels)) {
                kept.prototype_ids.push_back(k);
                kept.transforms.insert(kept.transforms.end(), xf, xf + steps);
                ++out.instances_kept;
                continue;
            }
            const std::string& material = is.prototypes[k].material;
            auto it = disc_set_of.find(material);
            if (it == disc_set_of.end()) {
                DiscSet ds;
                ds.name = is.name + ":discs:" + material;
                ds.motion_steps = steps;
                ds.material = material;
                ds.object_id = is.object_id;
                it = disc_set_of.emplace(material, out.geometry.discs.size()).first;
                out.geometry.discs.push_back(std::move(ds));
            }
            DiscSet& ds = out.geometry.discs[it->second];
            const glm::vec4& d = pm->prototype_discs[k];
            const float r = scale * std::sqrt(std::max(0.0f, d.x) / common::kPiF);
            for (uint32_t t = 0; t < steps; ++t) {
                const glm::mat3 nt = glm::transpose(glm::inverse(glm::mat3(xf[t])));
                ds.xyzr.emplace_back(glm::vec3(xf[t][3]), r);
                ds.normals.push_back(glm::normalize(nt * glm::vec3(d.y, d.z, d.w)));
            }
            ++out.instances_as_discs;
        }
        out.geometry.instances.push_back(std::move(kept));

        // The haze: every place of the snowfall where no particle is drawn.
        HazeDesc h;
        h.name = pm->name;
        h.medium_min = pm->medium_min;
        h.medium_max = pm->medium_max;
        h.particle_min = pm->particle_min;
        h.particle_max = pm->particle_max;
        h.centre = view.eye;
        h.radius = haze_distance;
        h.number_density = pm->number_density;
        h.object_id = is.object_id;
        const size_t stride = std::max<size_t>(1, (n + kMaxHazeDiscs - 1) / kMaxHazeDiscs);
        std::map<std::string, uint16_t> material_index;
        for (size_t i = 0; i < n; i += stride) {
            const uint32_t k = is.prototype_ids[i];
            const glm::mat4& xf = is.transforms[i * steps];
            const glm::vec4& d = pm->prototype_discs[k];
            const float scale = uniform_scale(xf);
            const glm::vec3 normal = glm::normalize(glm::transpose(glm::inverse(glm::mat3(xf))) * glm::vec3(d.y, d.z, d.w));
            h.discs.emplace_back(normal, std::max(0.0f, d.x) * scale * scale);
            const std::string& material = is.prototypes[k].material;
            auto it = material_index.find(material);
            if (it == material_index.end()) {
                it = material_index.emplace(material, uint16_t(h.materials.size())).first;
                h.materials.push_back(material);
            }
            h.material_of.push_back(it->second);
        }
        const bool beyond_box = glm::any(glm::lessThan(h.medium_min, h.particle_min)) ||
                                glm::any(glm::greaterThan(h.medium_max, h.particle_max));
        if (!h.discs.empty() && h.number_density > 0 && (std::isfinite(h.radius) || beyond_box))
            out.hazes.push_back(std::move(h));
    }
    return out;
}

}  // namespace snowfx::render
