#include "render/lights/light_area.h"

#include "render/sampling/sampling.h"

#include <stdexcept>

namespace snowfx::render {
namespace {

float triangle_area(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
    return 0.5f * glm::length(glm::cross(p1 - p0, p2 - p0));
}

// World area of prototype triangle `t` under the linear part of xf.
float placed_area(const TriangleMesh& m, uint32_t t, const glm::mat4& xf) {
    const glm::mat3 a(xf);
    const glm::vec3 p0 = m.positions[m.indices[3 * t]], p1 = m.positions[m.indices[3 * t + 1]],
                    p2 = m.positions[m.indices[3 * t + 2]];
    return 0.5f * glm::length(glm::cross(a * (p1 - p0), a * (p2 - p0)));
}

// The part of u left over inside the bin that sampled it, as a fresh number in [0, 1).
float reuse(const Distribution1D& d, float sampled, int bin) {
    return std::clamp(sampled * float(d.size()) - float(bin), 0.0f, 0x1.fffffep-1f);
}

// Uniform barycentrics (b1, b2) from two numbers (pbrt-v4 SampleUniformTriangle).
glm::vec2 uniform_triangle(float u0, float u1) {
    float b0, b1;
    if (u0 < u1) { b0 = u0 / 2; b1 = u1 - b0; }
    else { b1 = u1 / 2; b0 = u0 - b1; }
    return {b1, 1 - b0 - b1};
}

bool emits(const glm::vec3& e) { return e.x > 0 || e.y > 0 || e.z > 0; }

}  // namespace

// Triangle choice by prototype-space area.
AreaLight::PrototypeTable AreaLight::make_table(const TriangleMesh& m) {
    PrototypeTable pt;
    pt.mesh = &m;
    std::vector<float> areas(m.triangle_count());
    for (size_t t = 0; t < areas.size(); ++t) {
        areas[t] = triangle_area(m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]],
                                 m.positions[m.indices[3 * t + 2]]);
        pt.area += areas[t];
    }
    pt.triangles = std::make_unique<Distribution1D>(std::move(areas));
    return pt;
}

AreaLight::AreaLight(const RenderObject& o, glm::vec3 emission) : obj_(o), emission_(emission) {
    if (o.kind != RenderObject::Kind::Mesh) throw std::runtime_error("object '" + o.name + "': not a mesh");
    const TriangleMesh& m = *o.mesh;
    if (o.motion.empty()) {
        std::vector<float> areas(m.triangle_count());
        double total = 0;
        for (size_t t = 0; t < areas.size(); ++t) {
            areas[t] = triangle_area(o.world_positions[m.indices[3 * t]], o.world_positions[m.indices[3 * t + 1]],
                                     o.world_positions[m.indices[3 * t + 2]]);
            total += areas[t];
        }
        area_ = float(total);
        power_ = kPi * luminance(emission) * area_;
        dist_ = std::make_unique<Distribution1D>(std::move(areas));
        return;
    }
    // Moving: one emitter, the mesh under its motion.
    prototypes_.push_back(make_table(m));
    emitters_.push_back({o.motion.data(), uint32_t(o.motion.size()), 0, emission});
    emitter_prob_ = {1.0f};
    emitter_dist_ = std::make_unique<Distribution1D>(emitter_prob_);
    double world = 0;
    for (uint32_t t = 0; t < m.triangle_count(); ++t) world += placed_area(m, t, o.motion[0]);
    area_ = float(world);
    power_ = kPi * luminance(emission) * area_;
}

AreaLight::AreaLight(const RenderObject& o, const std::vector<glm::vec3>& prototype_emission) : obj_(o) {
    if (o.kind != RenderObject::Kind::Instances || !o.instances)
        throw std::runtime_error("object '" + o.name + "': not an instance set");
    const InstanceSet& is = *o.instances;
    if (prototype_emission.size() != is.prototypes.size())
        throw std::runtime_error("instance set '" + o.name + "': one emission per prototype expected");
    prototypes_.resize(is.prototypes.size());
    for (size_t p = 0; p < is.prototypes.size(); ++p) {
        if (emits(prototype_emission[p])) prototypes_[p] = make_table(*is.prototypes[p].mesh);
    }
    const uint32_t steps = std::max(1u, is.motion_steps);
    instance_emitter_.assign(is.prototype_ids.size(), -1);
    std::vector<float> weight;
    double power = 0, world_total = 0;
    for (size_t i = 0; i < is.prototype_ids.size(); ++i) {
        const uint32_t p = is.prototype_ids[i];
        if (p >= prototypes_.size() || !prototypes_[p].mesh || !(prototypes_[p].area > 0)) continue;
        const glm::mat4* xf = &is.transforms[i * steps];
        double world = 0;  // exact world area at shutter open
        for (uint32_t t = 0; t < prototypes_[p].mesh->triangle_count(); ++t)
            world += placed_area(*prototypes_[p].mesh, t, xf[0]);
        if (!(world > 0)) continue;
        instance_emitter_[i] = int(emitters_.size());
        emitters_.push_back({xf, steps, p, prototype_emission[p]});
        const float w = float(luminance(prototype_emission[p]) * world);
        weight.push_back(w);
        power += w;
        world_total += world;
    }
    area_ = float(world_total);
    power_ = float(kPi * power);
    if (emitters_.empty()) return;
    emitter_prob_.resize(weight.size());
    for (size_t e = 0; e < weight.size(); ++e) emitter_prob_[e] = power > 0 ? float(weight[e] / power) : 0.0f;
    emitter_dist_ = std::make_unique<Distribution1D>(std::move(weight));
}

bool AreaLight::sample(const SurfaceHit& ref, glm::vec2 u, LightSample* s) const {
    if (emitter_dist_) return sample_transformed(ref, u, s);
    if (!dist_ || area_ <= 0) return false;
    int tri;
    float pdf_tri;
    const float ux = dist_->sample(u.x, &pdf_tri, &tri);
    const glm::vec2 b = uniform_triangle(reuse(*dist_, ux, tri), u.y);
    SurfaceHit lh;
    triangle_hit(obj_, uint32_t(tri), b.x, b.y, &lh);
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

// u.x picks the emitter, u.y the triangle; what is left of both places the point.
bool AreaLight::sample_transformed(const SurfaceHit& ref, glm::vec2 u, LightSample* s) const {
    int e;
    float pdf_unused;
    const float ue = emitter_dist_->sample(u.x, &pdf_unused, &e);
    const Emitter& em = emitters_[e];
    const PrototypeTable& pt = prototypes_[em.prototype];
    int tri;
    const float ut = pt.triangles->sample(u.y, &pdf_unused, &tri);
    const glm::vec2 b = uniform_triangle(reuse(*emitter_dist_, ue, e), reuse(*pt.triangles, ut, tri));
    const glm::mat4 xf = interpolate_transform(em.steps, em.step_count, ref.time);
    SurfaceHit lh;
    triangle_hit(*pt.mesh, uint32_t(tri), b.x, b.y, xf, &lh);
    const float pdf_a = area_pdf(e, uint32_t(tri), xf);
    const glm::vec3 d = lh.p - ref.p;
    const float d2 = glm::dot(d, d);
    if (d2 == 0 || !(pdf_a > 0)) return false;
    s->wi = d / std::sqrt(d2);
    const float cos_l = -glm::dot(s->wi, lh.ng);
    if (cos_l <= 0) return false;
    s->p = lh.p;
    s->L = em.emission;
    s->pdf = pdf_a * d2 / cos_l;
    return std::isfinite(s->pdf);
}

float AreaLight::area_pdf(int e, uint32_t tri, const glm::mat4& xf) const {
    const PrototypeTable& pt = prototypes_[emitters_[e].prototype];
    const float world = placed_area(*pt.mesh, tri, xf);
    if (!(world > 0)) return 0;
    return emitter_prob_[e] * float(pt.triangles->value(int(tri)) / pt.area) / world;
}

float AreaLight::pdf_hit(const glm::vec3& ref_p, const SurfaceHit& hit) const {
    const glm::vec3 d = hit.p - ref_p;
    const float d2 = glm::dot(d, d);
    const float cos_l = std::abs(glm::dot(glm::normalize(d), hit.ng));
    if (cos_l == 0) return 0;
    if (!emitter_dist_) return area_ > 0 ? d2 / (cos_l * area_) : 0;
    int e = 0;
    if (obj_.kind == RenderObject::Kind::Instances) {
        if (hit.instance >= instance_emitter_.size() || instance_emitter_[hit.instance] < 0) return 0;
        e = instance_emitter_[hit.instance];
    }
    const Emitter& em = emitters_[e];
    if (hit.prim_id >= prototypes_[em.prototype].mesh->triangle_count()) return 0;
    const glm::mat4 xf = interpolate_transform(em.steps, em.step_count, hit.time);
    return area_pdf(e, hit.prim_id, xf) * d2 / cos_l;
}

}  // namespace snowfx::render
