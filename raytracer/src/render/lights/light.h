// Light interface and registry. Lights given in the scene file ("sun",
// "sky", "environment", "point") are created by type name through the
// registry; emissive meshes become AreaLights (light_area.h) automatically.
// Radiance units: linear Rec.709; 1.0 of sun irradiance ≈ 100 klux (the sky
// model uses the same scale, so sun and sky stay consistent).
#pragma once

#include "render/geometry/hit.h"
#include "scene/param_table.h"
#include "scene/scene.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace snowfx::render {

struct LightSample {
    glm::vec3 L{0.0f};     // incident radiance (or intensity/d² for delta lights)
    glm::vec3 wi{0.0f};    // unit direction from the shading point to the light
    float pdf = 0;         // solid angle (1 for delta lights)
    glm::vec3 p{0.0f};     // point on the light (finite lights)
    bool infinite = false; // shadow ray to infinity along wi
    bool delta = false;
    // Shadow rays of nearby points towards this light are nearly parallel (a
    // distant light of small angular size, the sun): worth tracing as packets.
    bool coherent = false;
};

class Light {
public:
    virtual ~Light() = default;
    virtual bool sample(const SurfaceHit& ref, glm::vec2 u, LightSample* s) const = 0;
    // Infinite lights: radiance arriving from direction `dir` (unit, pointing away
    // from the scene), and the solid-angle pdf sample() would have for it.
    virtual glm::vec3 le(const glm::vec3& /*dir*/) const { return glm::vec3(0); }
    virtual float pdf(const glm::vec3& /*dir*/) const { return 0; }
    // Both of the above at once (escaped rays need both; one map lookup).
    virtual glm::vec3 le_pdf(const glm::vec3& dir, float* pdf) const {
        *pdf = this->pdf(dir);
        return le(dir);
    }
    // The same for n lanes of the wavefront at once: sample_many makes
    // sample(*refs[k], u[k], out[k]) and marks a failed one by out[k]->pdf = 0;
    // le_pdf_many sets L[k] = le_pdf(dirs[k], &pdf[k]). A baked sky overrides
    // them so that its lanes' texel reads overlap (they miss the cache: the
    // traversal between two lookups evicts them).
    virtual void sample_many(int n, const SurfaceHit* const* refs, const glm::vec2* u, LightSample* const* out) const {
        for (int k = 0; k < n; ++k)
            if (!sample(*refs[k], u[k], out[k])) out[k]->pdf = 0;
    }
    virtual void le_pdf_many(int n, const glm::vec3* dirs, glm::vec3* L, float* pdf) const {
        for (int k = 0; k < n; ++k) L[k] = le_pdf(dirs[k], &pdf[k]);
    }
    virtual bool is_infinite() const { return false; }
    // Estimated power (luminance) reaching a scene bounded by a sphere of
    // radius scene_radius (after pbrt-v4's Light::Phi): next-event estimation
    // picks lights in proportion to it. Distant and infinite lights count the
    // irradiance they give a surface facing them over the sphere's 4π R²
    // (sun: 4π R² E; sky: 4π R² · π × its mean radiance), not pbrt-v4's
    // power through the cross-section (π R² E for the sun), which undersamples
    // the sun against a sky by 4x. A constant sky returns 0: next-event
    // estimation leaves it to BSDF sampling, which finds it with a density
    // proportional to the BSDF's (a light sample would be uniform over the
    // sphere), and gives its light samples to the other lights (on the
    // covered dragon: docs/peer-noise-sources.md). With no other light it is
    // sampled all the same (all weights 0: uniform selection).
    virtual float power(float scene_radius) const = 0;
    virtual bool is_delta() const { return false; }
};

struct LightContext {
    const std::vector<LightDesc>* all = nullptr;  // every light of the scene (the sky looks up the sun)
    std::string scene_dir;
    std::string json_path;  // e.g. "/lights/2", for errors
};

using LightFactory = std::function<std::unique_ptr<Light>(const ParamSet&, const LightContext&)>;

struct LightType {
    std::string name;
    ParamTable params;
    LightFactory create;
};

struct LightRegistrar {
    LightRegistrar(std::string name, ParamTable params, LightFactory create);
};

const LightType* find_light_type(const std::string& name);
std::vector<std::string> registered_light_types();

// Direction towards the sun of a "sun" light's parameters (unit, Y up).
glm::vec3 sun_direction(const ParamSet& sun_params);

}  // namespace snowfx::render
