#include "render/light_area.h"

#include "render/sampling.h"

#include <stdexcept>

namespace snowfx::render {

AreaLight::AreaLight(const RenderObject& o, glm::vec3 emission) : obj_(o), emission_(emission) {
    if (o.kind != RenderObject::Kind::Mesh || !o.motion.empty())
        throw std::runtime_error("object '" + o.name + "': emissive materials are supported on static meshes only");
    const TriangleMesh& m = *o.mesh;
    std::vector<float> areas(m.triangle_count());
    double total = 0;
    for (size_t t = 0; t < areas.size(); ++t) {
        const glm::vec3 p0 = o.world_positions[m.indices[3 * t]], p1 = o.world_positions[m.indices[3 * t + 1]],
                        p2 = o.world_positions[m.indices[3 * t + 2]];
        areas[t] = 0.5f * glm::length(glm::cross(p1 - p0, p2 - p0));
        total += areas[t];
    }
    area_ = float(total);
    dist_ = std::make_unique<Distribution1D>(std::move(areas));
}

bool AreaLight::sample(const SurfaceHit& ref, glm::vec2 u, LightSample* s) const {
    if (area_ <= 0) return false;
    int tri;
    float pdf_tri;
    const float ux = dist_->sample(u.x, &pdf_tri, &tri);
    // Reuse the remainder of u.x within the chosen bin as a fresh number.
    const float n = float(dist_->size());
    const float u0 = std::clamp(ux * n - float(tri), 0.0f, 0x1.fffffep-1f);
    // Uniform barycentrics (pbrt-v4 SampleUniformTriangle).
    float b0, b1;
    if (u0 < u.y) { b0 = u0 / 2; b1 = u.y - b0; }
    else { b1 = u.y / 2; b0 = u0 - b1; }
    SurfaceHit lh;
    triangle_hit(*obj_.mesh, obj_.world_positions.data(), uint32_t(tri), b1, 1 - b0 - b1, nullptr, &lh);
    const glm::vec3 d = lh.p - ref.p;
    const float d2 = glm::dot(d, d);
    if (d2 == 0) return false;
    s->wi = d / std::sqrt(d2);
    const float cos_l = -glm::dot(s->wi, lh.ng);
    if (cos_l <= 0) return false;  // back side does not emit
    s->p = lh.p;
    s->L = emission_;
    s->pdf = d2 / (cos_l * area_);
    return true;
}

float AreaLight::power(float) const { return kPi * luminance(emission_) * area_; }

float AreaLight::pdf_hit(const glm::vec3& ref_p, const SurfaceHit& hit) const {
    const glm::vec3 d = hit.p - ref_p;
    const float d2 = glm::dot(d, d);
    const float cos_l = std::abs(glm::dot(glm::normalize(d), hit.ng));
    if (cos_l == 0 || area_ <= 0) return 0;
    return d2 / (cos_l * area_);
}

}  // namespace snowfx::render
