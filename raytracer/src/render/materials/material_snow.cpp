// "snow": snow as a scattering volume inside the closed snow mesh plus a thin
// surface lobe of ice facets (media/ holds the optics and the random walk).
//
// Volume: random-walk subsurface scattering with a Henyey–Greenstein phase
// function and an index-matched boundary (snow is mostly air: a smooth
// IOR-1.31 interface would wrongly darken it, docs/snow-optics.md §5). Walks
// intersect only their own object (the integrator's ObjectTracer: a robust
// per-object Embree scene) and the opaque host the snow lies on, which
// reflects them back in with its albedo (object_boundary.h: thin snow shows
// its host as much as the layer lets light through); the path continues
// from the exit point with a Lambertian exit lobe and next-event estimation.
// Surface: a low-weight rough GGX reflection with ice Fresnel (IOR 1.31):
// the sheen of the grains' facets. In direct sun the facets glint: the lobe
// is resolved into discrete facets of the grain's size (glints.h), on by
// default; the glints' mean is the smooth lobe. Energy conservation: a
// sample either reflects off a facet or enters the volume, never both, so
// what the lobe reflects does not enter the volume (and light a facet
// reflects into neighbouring facets enters the snow: a white furnace stays
// exactly 1).
//
// Parameters: the table in params() below is their one description (name,
// type, default, range, unit, doc); `snowfx schema materials --markdown`
// prints it as docs/parameters/materials.md#snow, and docs/snow-optics.md
// explains the modes. Physical values given explicitly override a preset's;
// the ice preset's roughness defaults to 0 (smooth ice).
#include "media/random_walk.h"
#include "media/rng.h"
#include "media/snow_optics.h"
#include "media/walk_counters.h"
#include "render/materials/dielectric_bsdf.h"
#include "render/materials/glints.h"
#include "render/materials/material_registry.h"
#include "render/lights/light.h"
#include "render/materials/microfacet.h"
#include "render/materials/object_boundary.h"
#include "scene/param_table.h"
#include "render/sampling/sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <stdexcept>

namespace snowfx::render {
namespace {

ParamTable params() {
    return {
        ParamRow::choice("mode", "preset", "physical|artist|preset|coefficients", "how the snow is described"),
        ParamRow::choice("preset", "fresh", "fresh|fine|rounded|coarse|wet|packed|ice",
                         "preset mode: snow type; ice = solid ice dielectric (IOR 1.31)"),
        ParamRow::real("density", 100, 1e-3, 917, "kg/m^3", "snow density"),
        ParamRow::real("ssa", 60, 1e-6, 1e6, "m^2/kg", "specific surface area"),
        ParamRow::real("grain_radius", 0, 0, 1, "m", "optical grain radius; > 0 replaces ssa"),
        ParamRow::real("B", 1.6, 1e-3, 10, "", "absorption enhancement of ice grains"),
        ParamRow::real("impurity", 0, 0, 0.999, "kg/kg", "impurity mass fraction (1e-7 = 100 ppb)"),
        ParamRow::choice("impurity_type", "soot", "soot|dust", "soot: MAC 7.5 m^2/g, AAE 1; dust: 0.1 m^2/g, AAE 3"),
        ParamRow::real("g", 0.85, -0.999, 0.999, "", "Henyey-Greenstein asymmetry"),
        ParamRow::bounded_vec3("color", ParamType::Color, glm::dvec3(0.95, 0.96, 0.98), 1e-3, 1, "", "artist: target diffuse albedo"),
        ParamRow::bounded_vec3("mfp", ParamType::Vec3, glm::dvec3(4e-4, 3.5e-4, 3e-4), 1e-7, 1e3, "m", "artist: mean free path per channel"),
        ParamRow::bounded_vec3("sigma_t", ParamType::Vec3, glm::dvec3(3000), 1e-6, 1e9, "1/m", "coefficients: extinction"),
        ParamRow::bounded_vec3("albedo", ParamType::Color, glm::dvec3(0.9999, 0.99995, 0.99999), 0, 1, "", "coefficients: single-scattering albedo"),
        ParamRow::real("specular", 1, 0, 1, "", "weight of the ice-facet lobe (times Fresnel, IOR 1.31)"),
        ParamRow::real("roughness", 0.45, 0, 1, "", "facet GGX roughness, alpha = roughness^2"),
        ParamRow::real("sparkle", 1, 0, 1, "", "glints in direct sun: 0 the smooth facet lobe, 1 every facet resolved"),
        ParamRow::real("sparkle_size", 0, 0, 1, "m", "glinting facet width; 0: the preset's grain size, else 6 x the optical radius"),
        ParamRow::number("max_bounces", ParamType::Int, 4096, 1024, 1 << 24, "",
                         "bounce cap of a random walk (energy beyond it is lost and counted); exact walks: max_bounces / (1 - g) events"),
        ParamRow::choice("walk", "fast", "fast|exact",
                         "fast: HG for 9 events, then the similarity-reduced isotropic medium (biased: within 0.4 % for "
                         "g <= 0.89, +3.8 % at g = 0.95); exact: HG throughout (6-8x the scattering events)"),
        ParamRow::number("exit_rays", ParamType::Int, 2, 0, 64, "",
                         "rays toward the sky (the lights only BSDF sampling finds) at each walk exit, averaged; "
                         "0: the exit lobe's one ray finds them"),
    };
}

// ---- the volume: a random walk against the object's own tracer ------------

class SnowVolume : public Subsurface {
public:
    SnowVolume(const media::MediumCoefficients& m, const media::WalkSettings& s) : medium_(m), settings_(s) {}

    SubsurfaceExit walk(const SurfaceHit& /*entry: the tracer's*/, const glm::vec3& wi, Sampler& sampler,
                        const ObjectTracer& object) const override {
        // One walk needs thousands of numbers: an own stream seeded from the
        // pixel sampler (deterministic per pixel, sample and depth).
        auto bits = [&] { return uint64_t(sampler.get1d() * 16777216.0f); };
        const uint64_t a = bits(), b = bits(), c = bits();
        media::Rng rng(media::mix_seed(a, b, c));
        // The split's shift: a pixel-sampler dimension (the same one in every
        // sample, whatever the walk's length), so that a pixel's exits see
        // the sky through a stratified set as the exit lobe's own ray did.
        const glm::vec2 shift = exit_rays_ > 0 ? sampler.get2d() : glm::vec2(0.0f);
        ObjectBoundary boundary(object, hosts_);
        const media::WalkResult r = media::random_walk(medium_, settings_, boundary.start(),
                                                       glm::normalize(glm::dvec3(wi)), boundary, rng);
        media::global_walk_counters().add(r);
        SubsurfaceExit ex;
        ex.bounces = r.bounces;
        if (!r.exited) return ex;
        ex.exited = true;
        ex.hit = boundary.last_hit();
        ex.weight = glm::vec3(r.weight);
        // Not at the camera ray's walks: there the exit lobe's one ray finds
        // the sky where it escapes and the bright snow around where it does
        // not, two terms of like radiance that one direction couples; split
        // apart, each keeps its own variance (measured: docs/walk-speed.md).
        if (exit_rays_ > 0 && lights_ && object.path_depth > 0 && object.can_escape())
            split_exit(object, shift, &ex);
        return ex;
    }
    // The frame's materials, by SurfaceHit::material: the hosts walks meet.
    void set_hosts(const std::vector<std::unique_ptr<Material>>* materials) { hosts_ = materials; }
    void set_lights(const std::vector<const Light*>* lights, const std::vector<float>* pmf) {
        lights_ = lights && pmf ? lights : nullptr;
        pmf_ = pmf;
    }
    void set_exit_rays(int n) { exit_rays_ = n; }

private:
    // Splitting at the exit: the exit lobe (Lambertian, cosine about ns)
    // would find the lights only BSDF sampling finds with one ray; here
    // exit_rays_ rays of the same density do, and the integrator drops the
    // exit lobe's own find (subsurface.h). The rays' 2D points are a rank-1
    // (Fibonacci) lattice of n points shifted by the sampler's point `shift`
    // (Cranley–Patterson rotation): each point is uniform, so the average
    // of their n values has the mean of one: unbiased. Independent points
    // from the walk's own stream were measured first and made the snow
    // noisier (docs/walk-speed.md): over a pixel's samples they lose the
    // stratification the exit lobe's sampler dimension had.
    void split_exit(const ObjectTracer& object, glm::vec2 shift, SubsurfaceExit* ex) const {
        const std::vector<const Light*>& lights = *lights_;
        const std::vector<float>& pmf = *pmf_;
        bool any = false;
        for (size_t i = 0; i < lights.size() && i < pmf.size(); ++i) any = any || pmf[i] == 0;
        if (!any) return;
        const SurfaceHit& h = ex->hit;
        const Frame frame(h.ns);
        glm::vec3 sum(0.0f);
        const int n = exit_rays_, g = lattice_generator(n);
        for (int k = 0; k < n; ++k) {
            float u1 = shift.x + float(k) / float(n), u2 = shift.y + float((k * g) % n) / float(n);
            u1 -= std::floor(u1);
            u2 -= std::floor(u2);
            const glm::vec3 wi = glm::normalize(frame.to_world(sample_cosine_hemisphere({u1, u2})));
            if (!(glm::dot(wi, h.ng) > 0) || !object.escapes(h, wi)) continue;
            for (size_t i = 0; i < lights.size() && i < pmf.size(); ++i)
                if (pmf[i] == 0) sum += lights[i]->le(wi);
        }
        media::global_walk_counters().add_split_exit();
        ex->split_rays = exit_rays_;
        ex->split_L = sum / float(exit_rays_);
    }

    // The second coordinate's generator of an n-point rank-1 lattice: the
    // Fibonacci one (F_{m-1} for n = F_m), else the integer nearest n / phi
    // that is coprime with n.
    static int lattice_generator(int n) {
        if (n <= 2) return 1;
        int a = 1, b = 2;
        while (b < n) { const int c = a + b; a = b; b = c; }
        if (b == n) return a;
        for (int d = 0;; ++d)
            for (int g : {int(std::lround(n / 1.6180339887)) + d, int(std::lround(n / 1.6180339887)) - d})
                if (g >= 1 && g < n && std::gcd(g, n) == 1) return g;
    }

    media::MediumCoefficients medium_;
    media::WalkSettings settings_;
    const std::vector<std::unique_ptr<Material>>* hosts_ = nullptr;
    const std::vector<const Light*>* lights_ = nullptr;
    const std::vector<float>* pmf_ = nullptr;
    int exit_rays_ = 0;
};

// ---- the surface: GGX facets with ice Fresnel ----------------------------

// The grains' facet lobe: GGX with ice Fresnel, weight w (w F <= 1).
struct FacetLobe {
    GGX ggx{0.2f};
    float weight = 0;
};

class Snow : public Material {
public:
    Snow(const media::MediumCoefficients& m, const media::WalkSettings& s, float specular, float roughness,
         float sparkle, float facet_size, int exit_rays)
        : volume_(m, s), medium_(m), glints_(facet_size, sparkle, std::max(1e-3f, roughness * roughness)) {
        volume_.set_exit_rays(exit_rays);
        lobe_.ggx = GGX(std::max(1e-3f, roughness * roughness));
        lobe_.weight = specular;
        for (int c = 0; c < 3; ++c) albedo_[c] = float(media::diffuse_albedo_closed_form(m.albedo[c], m.g));
    }

    void bind(const MaterialBinding& b) override {
        glints_.set_sources(b.suns);
        volume_.set_hosts(b.materials);
        volume_.set_lights(b.infinite_lights, b.infinite_light_pmf);
    }

    glm::vec3 eval(const SurfaceHit& h, const glm::vec3& wo, const glm::vec3& wi) const override {
        const float f = facet_eval(lobe_, wo, wi);
        return glm::vec3(f > 0 ? f * glints_.multiplier(h, wo, wi) : 0.0f);
    }
    float pdf(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override {
        // Sampling is proportional to the smooth lobe's f cos: see sample().
        return facet_eval(lobe_, wo, wi) * abs_cos_theta(wi);
    }
    bool sample(const SurfaceHit& h, const glm::vec3& wo, float uc, glm::vec2 u, BSDFSample* s) const override {
        if (sample_facet(h, wo, uc, u, s)) return true;
        // Into the volume, straight through (index-matched).
        s->wi = -wo;
        s->f = glm::vec3(0);
        s->pdf = 1;
        s->weight = glm::vec3(1);
        s->specular = true;
        return true;
    }
    glm::vec3 albedo(const SurfaceHit&) const override { return albedo_; }
    const Subsurface* subsurface() const override { return &volume_; }

private:
    // Reflection off the facet lobe: a visible facet normal, reflected off
    // with probability w F and kept if the neighbours do not mask it
    // (G2/G1), so pdf(wi) = D_vis/(4 wo.wm) w F G2/G1 = the smooth f cos(wi).
    // The weight is the glints' multiplier (1 for the smooth lobe). false:
    // the sample enters the volume.
    bool sample_facet(const SurfaceHit& h, const glm::vec3& wo, float uc, glm::vec2 u, BSDFSample* s) const {
        if (wo.z <= 0 || lobe_.weight <= 0) return false;
        const glm::vec3 wm = lobe_.ggx.sample_wm(wo, u);
        const float cos_om = glm::dot(wo, wm);
        const float p_reflect = std::min(1.0f, lobe_.weight * fresnel_dielectric(cos_om, float(media::kIceIor)));
        if (!(cos_om > 0 && uc < p_reflect)) return false;
        const glm::vec3 wi = 2 * cos_om * wm - wo;
        const float keep = wi.z > 0 ? lobe_.ggx.G(wo, wi) / lobe_.ggx.G1(wo) : 0;
        if (!(uc < p_reflect * keep && wi.z > 0)) return false;
        const float f = facet_eval(lobe_, wo, wi);
        const float glint = glints_.multiplier(h, wo, wi);
        s->wi = wi;
        s->f = glm::vec3(f * glint);
        s->pdf = f * wi.z;
        s->weight = glm::vec3(glint);
        s->specular = false;
        return s->pdf > 0;
    }
    // f of the smooth facet lobe (local shading frame): w F D G2 / (4 cos_o cos_i).
    static float facet_eval(const FacetLobe& l, const glm::vec3& wo, const glm::vec3& wi) {
        if (l.weight <= 0 || wo.z <= 0 || wi.z <= 0) return 0;
        const glm::vec3 wm = glm::normalize(wo + wi);
        const float cos_om = glm::dot(wo, wm);
        const float F = std::min(1.0f, l.weight * fresnel_dielectric(cos_om, float(media::kIceIor)));
        return F * l.ggx.D(wm) * l.ggx.G(wo, wi) / (4 * wo.z * wi.z);
    }

    SnowVolume volume_;
    media::MediumCoefficients medium_;
    FacetLobe lobe_;
    GlintField glints_;
    glm::vec3 albedo_{1.0f};
};

// Solid ice (preset "ice"): a dielectric of IOR 1.31, smooth unless roughness is given.
class Ice : public Material {
public:
    explicit Ice(float alpha) : bsdf_(float(media::kIceIor), alpha) {}
    glm::vec3 eval(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override { return bsdf_.eval(wo, wi); }
    float pdf(const SurfaceHit&, const glm::vec3& wo, const glm::vec3& wi) const override { return bsdf_.pdf(wo, wi); }
    bool sample(const SurfaceHit&, const glm::vec3& wo, float uc, glm::vec2 u, BSDFSample* s) const override {
        return bsdf_.sample(wo, uc, u, s);
    }
    glm::vec3 albedo(const SurfaceHit&) const override { return glm::vec3(1); }
    bool is_specular(const SurfaceHit&) const override { return bsdf_.is_smooth(); }

private:
    DielectricBSDF bsdf_;
};

// ---- parameters ----------------------------------------------------------

bool given(const ParamSet& p, const std::string& name) {
    return std::find(p.explicit_names.begin(), p.explicit_names.end(), name) != p.explicit_names.end();
}

media::MediumCoefficients coefficients(const ParamSet& p) {
    const std::string& mode = p.get_string("mode");
    if (mode == "artist")
        return media::artist_coefficients({p.get_vec3("color"), p.get_vec3("mfp"), p.get_float("g")});
    if (mode == "coefficients") {
        media::MediumCoefficients m;
        m.sigma_t = p.get_vec3("sigma_t");
        m.albedo = p.get_vec3("albedo");
        m.g = p.get_float("g");
        media::validate(m);
        return m;
    }
    media::PhysicalSnow s;
    const bool preset = mode == "preset";
    if (preset) s = media::snow_preset(p.get_string("preset"));
    auto take = [&](const char* name, double& field) {
        if (!preset || given(p, name)) field = p.get_float(name);
    };
    take("density", s.density);
    take("ssa", s.ssa);
    take("grain_radius", s.grain_radius);
    take("B", s.absorption_enhancement);
    take("g", s.g);
    media::set_impurity_type(s, p.get_string("impurity_type"));
    take("impurity", s.impurity);
    return media::physical_coefficients(s);
}

// Width of a glinting facet: sparkle_size, else the preset's grain size,
// else (physical mode, or a preset with ssa / grain_radius given) the size
// of a rounded grain of the optical radius r = 3 / (rho_ice SSA).
float facet_size(const ParamSet& p) {
    if (p.get_float("sparkle_size") > 0) return float(p.get_float("sparkle_size"));
    media::PhysicalSnow s;
    const bool preset = p.get_string("mode") == "preset";
    if (preset) s = media::snow_preset(p.get_string("preset"));
    const bool optical_given = given(p, "ssa") || given(p, "grain_radius");
    if (preset && s.grain_size > 0 && !optical_given) return float(s.grain_size);
    if (!preset || given(p, "ssa")) s.ssa = p.get_float("ssa");
    if (!preset || given(p, "grain_radius")) s.grain_radius = p.get_float("grain_radius");
    const double r = s.grain_radius > 0 ? s.grain_radius : 3.0 / (media::kIceDensity * s.ssa);
    return float(media::facet_size_from_optical_radius(r));
}

std::unique_ptr<Material> make(const ParamSet& p, const MaterialContext& ctx) {
    try {
        if (p.get_string("mode") == "preset" && p.get_string("preset") == "ice") {
            const float r = given(p, "roughness") ? float(p.get_float("roughness")) : 0.0f;
            return std::make_unique<Ice>(r * r);
        }
        const int max_bounces = int(p.get_int("max_bounces"));
        if (max_bounces < 1024)
            throw std::invalid_argument("snow: max_bounces must be >= 1024 (got " + std::to_string(max_bounces) + ")");
        const media::MediumCoefficients medium = coefficients(p);
        const media::WalkSettings walk = media::walk_settings(
            p.get_string("walk") == "exact" ? media::WalkMode::Exact : media::WalkMode::Fast, max_bounces, medium.g);
        const float specular = float(p.get_float("specular"));
        const float sparkle = float(p.get_float("sparkle"));
        if (!(specular >= 0 && specular <= 1)) throw std::invalid_argument("snow: specular must be in [0, 1]");
        if (!(sparkle >= 0 && sparkle <= 1)) throw std::invalid_argument("snow: sparkle must be in [0, 1]");
        return std::make_unique<Snow>(medium, walk, specular, float(p.get_float("roughness")), sparkle,
                                      facet_size(p), int(p.get_int("exit_rays")));
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error("material \"" + ctx.name + "\": " + e.what());
    }
}

MaterialRegistrar reg{"snow", params(), make};

}  // namespace
}  // namespace snowfx::render
