// Material interface. BSDF directions are in the local shading frame
// (z = shading normal ns, wo and wi unit, pointing away from the surface);
// f excludes the cosine. Materials are created by name through the registry
// (material_registry.h); each material file documents its parameters at top.
#pragma once

#include "render/geometry/hit.h"
#include "render/materials/subsurface.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <memory>
#include <vector>

namespace snowfx::render {

class Material;
class Light;

// A sun as glints see it: unit direction towards it, angular radius (rad).
struct GlintSource {
    glm::vec3 dir{0.0f, 1.0f, 0.0f};
    float half_angle = 0;
};

// What a material may look up once the frame's materials and lights exist
// (Material::bind): the frame's materials by index (SurfaceHit::material)
// and its suns.
struct MaterialBinding {
    const std::vector<std::unique_ptr<Material>>* materials = nullptr;
    std::vector<GlintSource> suns;
    // The frame's infinite lights and their selection pmf (FrameScene; read
    // at render time, so set_light_selection after bind() is seen).
    const std::vector<const Light*>* infinite_lights = nullptr;
    const std::vector<float>* infinite_light_pmf = nullptr;
};

struct BSDFSample {
    glm::vec3 wi{0.0f};      // local
    glm::vec3 weight{0.0f};  // f·|cos θi| / pdf
    glm::vec3 f{0.0f};
    float pdf = 0.0f;        // solid angle; for specular lobes, the discrete probability
    bool specular = false;   // delta lobe: no NEE/MIS with it
};

class Material {
public:
    virtual ~Material() = default;
    virtual glm::vec3 eval(const SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi) const = 0;
    virtual float pdf(const SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi) const = 0;
    // eval() and pdf() at once (next-event estimation needs both): materials
    // whose value and density share work (a half vector, D, Λ) override it.
    virtual glm::vec3 eval_pdf(const SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi, float* pdf_out) const {
        *pdf_out = pdf(h, wo, wi);
        return eval(h, wo, wi);
    }
    // uc, u: uniform random numbers. Returns false when no direction is produced.
    virtual bool sample(const SurfaceHit& h, const glm::vec3& wo, float uc, glm::vec2 u, BSDFSample* s) const = 0;
    // sample() for n lanes of the wavefront at once: lane k's hits[k], wo[k],
    // uc[k], u[k] into out[k], its return value into ok[k]. Each lane's
    // result is the one sample() gives it, bit for bit (a material that
    // overrides this computes sample() through the same code), so batching
    // changes no image. Materials whose sampling is a long chain of
    // arithmetic override it to run the lanes in SIMD.
    virtual void sample_many(int n, const SurfaceHit* const* hits, const glm::vec3* wo, const float* uc,
                             const glm::vec2* u, BSDFSample* out, uint8_t* ok) const {
        for (int k = 0; k < n; ++k) ok[k] = sample(*hits[k], wo[k], uc[k], u[k], &out[k]);
    }
    // eval_pdf() for n lanes at once (a batch's next-event estimates grouped
    // by material): lane k's hits[k], wo[k], wi[k] into f[k], pdf[k], bit for
    // bit what eval_pdf() gives it alone. A rough coat overrides it to run
    // eight lanes per SIMD instruction.
    virtual void eval_pdf_many(int n, const SurfaceHit* const* hits, const glm::vec3* wo, const glm::vec3* wi,
                               glm::vec3* f, float* pdf) const {
        for (int k = 0; k < n; ++k) f[k] = eval_pdf(*hits[k], wo[k], wi[k], &pdf[k]);
    }
    // Reflectance-like colour for the albedo AOV.
    virtual glm::vec3 albedo(const SurfaceHit& h) const = 0;
    // True if every lobe is a delta (NEE pointless).
    virtual bool is_specular(const SurfaceHit&) const { return false; }
    // Radiance emitted from the front side (dot(w, ng) > 0); zero for most.
    glm::vec3 emission() const { return emission_; }
    void set_emission(const glm::vec3& e) { emission_ = e; }
    // Random walk inside the object, see subsurface.h.
    virtual const Subsurface* subsurface() const { return nullptr; }
    // Called once per frame after every material and light is built; the
    // binding outlives the material's use in the frame.
    virtual void bind(const MaterialBinding&) {}

private:
    glm::vec3 emission_{0.0f};
};

}  // namespace snowfx::render
