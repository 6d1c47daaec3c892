// BSDF sampling: χ² goodness-of-fit of sampled directions against the
// pdf (merged low-count bins), pdf/eval consistency of samples, energy of
// smooth and rough dielectrics.
#include "chi_square.h"
#include "render/materials/material_registry.h"
#include "render/materials/microfacet.h"
#include "render/perf/simd8.h"
#include "scene/param_reader.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace snowfx;
using namespace snowfx::render;
using snowfx::test::gamma_q;

namespace {

std::unique_ptr<Material> make(const std::string& type, std::function<void(ParamSet&)> set = nullptr) {
    const MaterialType* t = find_material_type(type);
    EXPECT_TRUE(t) << type;
    ParamSet p = default_params(t->params);
    if (set) set(p);
    return t->create(p, MaterialContext{});
}

glm::vec3 dir(float cos_theta, float phi) {
    const float s = std::sqrt(std::max(0.0f, 1 - cos_theta * cos_theta));
    return {s * std::cos(phi), s * std::sin(phi), cos_theta};
}

// p-value of the χ² test of `m` sampled from wo.
double chi2_pvalue(const Material& m, const glm::vec3& wo, int n_samples, uint32_t seed) {
    const int nt = 20, np = 40;  // bins in cos θ ∈ [-1, 1] and φ
    std::vector<double> observed(nt * np, 0), expected(nt * np, 0);
    SurfaceHit h;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> U(0, 1);
    for (int i = 0; i < n_samples; ++i) {
        BSDFSample s;
        if (!m.sample(h, wo, U(rng), {U(rng), U(rng)}, &s) || s.specular) continue;
        const glm::vec3 w = glm::normalize(s.wi);
        float phi = std::atan2(w.y, w.x);
        if (phi < 0) phi += 2 * float(snowfx::common::kPi);
        const int it = std::min(nt - 1, int((w.z + 1) / 2 * nt)), ip = std::min(np - 1, int(phi / (2 * snowfx::common::kPi) * np));
        observed[it * np + ip] += 1;
    }
    const int sub = 24;
    for (int it = 0; it < nt; ++it)
        for (int ip = 0; ip < np; ++ip) {
            double sum = 0;
            for (int a = 0; a < sub; ++a)
                for (int b = 0; b < sub; ++b) {
                    const float c = -1 + 2 * (it + (a + 0.5f) / sub) / nt;
                    const float ph = 2 * float(snowfx::common::kPi) * (ip + (b + 0.5f) / sub) / np;
                    sum += m.pdf(h, wo, dir(c, ph));
                }
            const double area = (2.0 / nt) * (2 * snowfx::common::kPi / np);
            expected[it * np + ip] = sum / (sub * sub) * area * n_samples;
        }
    // Merge bins with expected < 5 into one pooled bin.
    double chi2 = 0, pool_o = 0, pool_e = 0;
    int dof = -1;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5) { pool_o += observed[i]; pool_e += expected[i]; continue; }
        chi2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        ++dof;
    }
    if (pool_e >= 5) { chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e; ++dof; }
    else if (pool_o > 10) return 0;  // samples where the pdf says there should be none
    return gamma_q(dof / 2.0, chi2 / 2.0);
}

struct Case { std::string type; float roughness; float cos_o; };

}  // namespace

TEST(BsdfSampling, ChiSquareGoodnessOfFit) {
    const std::vector<Case> cases = {{"conductor", 0.3f, 0.9f}, {"conductor", 0.6f, 0.3f}, {"conductor", 0.2f, 0.5f},
                                     {"dielectric", 0.4f, 0.8f}, {"dielectric", 0.6f, -0.5f}, {"dielectric", 0.3f, 0.2f},
                                     {"coated_diffuse", 0.4f, 0.7f}, {"diffuse", 0.0f, 0.5f}};
    const double alpha = 0.01 / cases.size();  // Šidák-like correction over the cases
    uint32_t seed = 1;
    for (const Case& c : cases) {
        auto m = make(c.type, [&](ParamSet& p) {
            if (p.has("roughness")) p.set("roughness", double(c.roughness));
            if (c.type == "dielectric") p.set("ior", 1.31);
        });
        const glm::vec3 wo = dir(c.cos_o, 0.7f);
        const double pv = chi2_pvalue(*m, wo, 200000, seed++);
        EXPECT_GT(pv, alpha) << c.type << " roughness " << c.roughness << " cos_o " << c.cos_o;
    }
}

TEST(BsdfSampling, SampledPdfAndValueMatchEvalAndPdf) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> U(0, 1);
    for (const char* type : {"conductor", "dielectric", "coated_diffuse", "diffuse"}) {
        auto m = make(type, [](ParamSet& p) { if (p.has("roughness")) p.set("roughness", 0.5); });
        SurfaceHit h;
        int checked = 0;
        for (int i = 0; i < 2000; ++i) {
            const glm::vec3 wo = dir(2 * U(rng) - 1, 6.28f * U(rng));
            BSDFSample s;
            if (!m->sample(h, wo, U(rng), {U(rng), U(rng)}, &s) || s.specular) continue;
            const float pdf = m->pdf(h, wo, s.wi);
            const glm::vec3 f = m->eval(h, wo, s.wi);
            ASSERT_NEAR(pdf, s.pdf, 1e-3f * s.pdf + 1e-6f) << type;
            ASSERT_NEAR(f.x, s.f.x, 1e-3f * s.f.x + 1e-6f) << type;
            ASSERT_NEAR(s.weight.y, s.f.y * std::abs(s.wi.z) / s.pdf, 1e-3f * s.weight.y + 1e-6f) << type;
            ++checked;
        }
        EXPECT_GT(checked, 500) << type;
    }
}

TEST(Dielectric, SmoothConservesEnergyAndMatchesFresnel) {
    EXPECT_NEAR(fresnel_dielectric(1.0f, 1.31f), 0.01801f, 2e-5f);
    // Critical angle from inside: 49.76°.
    EXPECT_LT(fresnel_dielectric(-std::cos(49.7f * float(snowfx::common::kPi) / 180), 1.31f), 1.0f);
    EXPECT_EQ(fresnel_dielectric(-std::cos(49.85f * float(snowfx::common::kPi) / 180), 1.31f), 1.0f);
    auto m = make("dielectric", [](ParamSet& p) { p.set("ior", 1.31); });
    SurfaceHit h;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> U(0, 1);
    for (float c : {0.95f, 0.5f, 0.1f, -0.9f, -0.5f}) {
        const glm::vec3 wo = dir(c, 0.3f);
        double energy = 0, reflected = 0;
        const int n = 4000;
        for (int i = 0; i < n; ++i) {
            BSDFSample s;
            ASSERT_TRUE(m->sample(h, wo, U(rng), {U(rng), U(rng)}, &s));
            ASSERT_TRUE(s.specular);
            const bool refl = s.wi.z * wo.z > 0;
            // Radiance transport scales transmission by 1/η'²: undo it for energy.
            const double etap = wo.z > 0 ? 1.31 : 1 / 1.31;
            energy += refl ? s.weight.x : s.weight.x * etap * etap;
            reflected += refl;
        }
        EXPECT_NEAR(energy / n, 1.0, 1e-5) << "cos " << c;
        const double R = fresnel_dielectric(c, 1.31f);
        EXPECT_NEAR(reflected / n, R, 4 * std::sqrt(R * (1 - R) / n) + 1e-9) << "cos " << c;
    }
}

TEST(Dielectric, RoughLosesOnlyWhatSingleScatteringLoses) {
    // Energy of a rough dielectric (R + η'²T) vs the single-scattering albedo
    // of a perfect GGX mirror (F = 1) of the same roughness: the missing
    // energy is multiple scattering between microfacets in both.
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> U(0, 1);
    for (float r : {0.2f, 0.5f, 0.8f}) {
        auto d = make("dielectric", [&](ParamSet& p) { p.set("ior", 1.31); p.set("roughness", double(r)); });
        auto mirror = make("conductor", [&](ParamSet& p) {
            p.set("roughness", double(r));
            p.set("eta", glm::dvec3(1.0));
            p.set("k", glm::dvec3(100.0));  // F ≈ 0.9996
        });
        SurfaceHit h;
        const glm::vec3 wo = dir(0.7f, 0.0f);
        const int n = 200000;
        double e = 0, e2 = 0, m = 0, m2 = 0;
        for (int i = 0; i < n; ++i) {
            BSDFSample s;
            double v = 0;
            if (d->sample(h, wo, U(rng), {U(rng), U(rng)}, &s))
                v = s.wi.z * wo.z > 0 ? s.weight.x : s.weight.x * 1.31 * 1.31;
            e += v; e2 += v * v;
            double w = 0;
            if (mirror->sample(h, wo, U(rng), {U(rng), U(rng)}, &s)) w = s.weight.x;
            m += w; m2 += w * w;
        }
        e /= n; m /= n;
        const double se_e = std::sqrt((e2 / n - e * e) / n), se_m = std::sqrt((m2 / n - m * m) / n);
        EXPECT_LE(e, 1 + 4 * se_e) << "roughness " << r;
        EXPECT_LT(m, 1.0) << "roughness " << r;
        // Loss of the dielectric no larger than the mirror's (plus 1 % for the Fresnel weighting).
        EXPECT_GE(e, m - 4 * std::sqrt(se_e * se_e + se_m * se_m) - 0.01) << "roughness " << r;
    }
}

// eval_pdf() (next-event estimation's one call) equals eval() and pdf() for
// every material, over direction pairs on both sides, including opposite ones.
TEST(BsdfSampling, EvalPdfEqualsEvalAndPdf) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> U(0, 1);
    const std::vector<std::string> types = registered_material_types();
    EXPECT_GE(types.size(), 5u);
    for (const std::string& type : types) {
        for (double roughness : {0.0, 0.5}) {
            bool rough = false;
            auto m = make(type, [&](ParamSet& p) {
                if (p.has("roughness")) { p.set("roughness", roughness); rough = roughness > 0; }
            });
            SurfaceHit h;
            int nonzero = 0;
            for (int i = 0; i < 2000; ++i) {
                const glm::vec3 wo = dir(2 * U(rng) - 1, 6.28f * U(rng)), wi = dir(2 * U(rng) - 1, 6.28f * U(rng));
                float pdf = -1;
                const glm::vec3 f = m->eval_pdf(h, wo, wi, &pdf);
                const float pdf_ref = m->pdf(h, wo, wi);
                const glm::vec3 f_ref = m->eval(h, wo, wi);
                ASSERT_NEAR(pdf, pdf_ref, 1e-4f * pdf_ref + 1e-7f) << type << " roughness " << roughness;
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(f[c], f_ref[c], 1e-4f * f_ref[c] + 1e-7f) << type << " roughness " << roughness;
                nonzero += pdf_ref > 0;
            }
            // Glossy and diffuse lobes have a density almost everywhere on their side.
            if (rough || type == "diffuse" || type == "coated_diffuse") {
                EXPECT_GT(nonzero, 400) << type << " roughness " << roughness;
            }
        }
    }
}

// The wavefront samples a batch of lanes with one sample_many() call (a rough
// coat and a diffuse base run eight lanes per SIMD instruction). Every lane
// must get exactly what sample() gives it alone, whatever its position in
// the batch: 150 lanes are two whole 64-lane chunks and a part chunk that
// is not a whole number of vectors. Lanes at the disk's centre (u = 0.5)
// and at grazing wo.z = 0 are included.
TEST(BsdfSampling, SampleManyIsSampleLaneByLane) {
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> U(0, 1);
    for (const std::string& type : registered_material_types()) {
        for (double roughness : {0.0, 0.3}) {
            auto m = make(type, [&](ParamSet& p) {
                if (p.has("roughness")) p.set("roughness", roughness);
            });
            const int n = 150;
            std::vector<SurfaceHit> hits(n);
            std::vector<const SurfaceHit*> refs(n);
            std::vector<glm::vec3> wo(n);
            std::vector<float> uc(n);
            std::vector<glm::vec2> u(n);
            for (int k = 0; k < n; ++k) {
                refs[k] = &hits[k];
                wo[k] = k % 50 == 7 ? glm::vec3(1, 0, 0) : dir(2 * U(rng) - 1, 6.28f * U(rng));
                uc[k] = U(rng);
                u[k] = k % 50 == 11 ? glm::vec2(0.5f) : glm::vec2(U(rng), U(rng));
            }
            std::vector<BSDFSample> batch(n);
            std::vector<uint8_t> ok(n, 2);
            m->sample_many(n, refs.data(), wo.data(), uc.data(), u.data(), batch.data(), ok.data());
            int produced = 0;
            for (int k = 0; k < n; ++k) {
                BSDFSample alone;
                const bool ok_alone = m->sample(hits[k], wo[k], uc[k], u[k], &alone);
                ASSERT_EQ(ok[k], uint8_t(ok_alone)) << type << " roughness " << roughness << " lane " << k;
                if (!ok_alone) continue;
                ++produced;
                const BSDFSample& b = batch[k];
                auto same = [](const glm::vec3& a, const glm::vec3& c) { return std::memcmp(&a, &c, sizeof a) == 0; };
                EXPECT_TRUE(same(b.wi, alone.wi) && same(b.f, alone.f) && same(b.weight, alone.weight) &&
                            std::memcmp(&b.pdf, &alone.pdf, sizeof b.pdf) == 0 && b.specular == alone.specular)
                    << type << " roughness " << roughness << " lane " << k;
            }
            EXPECT_GT(produced, n / 4) << type << " roughness " << roughness;
        }
    }
}

// Next-event estimation evaluates a batch's BSDFs with one eval_pdf_many()
// call per material (a rough coat runs eight lanes per SIMD instruction):
// every lane must get exactly what eval_pdf() gives it alone, whatever its
// position in the batch (150 lanes: whole vectors and a part one), on both
// sides of the surface, with wi on the other side, at grazing wo.z = 0 and
// wi = -wo (no half vector), for smooth and rough coats and every material.
TEST(BsdfSampling, EvalPdfManyIsEvalPdfLaneByLane) {
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> U(0, 1);
    for (const std::string& type : registered_material_types()) {
        for (double roughness : {0.0, 0.09, 0.3, 1.0}) {
            auto m = make(type, [&](ParamSet& p) {
                if (p.has("roughness")) p.set("roughness", roughness);
            });
            const int n = 150;
            std::vector<SurfaceHit> hits(n);
            std::vector<const SurfaceHit*> refs(n);
            std::vector<glm::vec3> wo(n), wi(n), f(n);
            std::vector<float> pdf(n, -1);
            for (int k = 0; k < n; ++k) {
                refs[k] = &hits[k];
                wo[k] = k % 50 == 7 ? glm::vec3(1, 0, 0) : dir(2 * U(rng) - 1, 6.28f * U(rng));
                wi[k] = k % 50 == 13 ? -wo[k] : dir(2 * U(rng) - 1, 6.28f * U(rng));
            }
            m->eval_pdf_many(n, refs.data(), wo.data(), wi.data(), f.data(), pdf.data());
            int nonzero = 0;
            for (int k = 0; k < n; ++k) {
                float pdf_alone = -1;
                const glm::vec3 f_alone = m->eval_pdf(hits[k], wo[k], wi[k], &pdf_alone);
                EXPECT_TRUE(std::memcmp(&f[k], &f_alone, sizeof f_alone) == 0 &&
                            std::memcmp(&pdf[k], &pdf_alone, sizeof pdf_alone) == 0)
                    << type << " roughness " << roughness << " lane " << k << ": f " << f[k].x << " vs " << f_alone.x
                    << ", pdf " << pdf[k] << " vs " << pdf_alone;
                nonzero += pdf_alone > 0;
            }
            if (type == "diffuse" || type == "coated_diffuse") EXPECT_GT(nonzero, n / 4) << type;
        }
    }
}

// The kernels eval()/pdf() run for one lane and sample_many() for eight are
// one template each (microfacet.h, simd8.h): a float call and an f8 lane
// give the same bits, over the whole range of their arguments (both sides of
// the interface, total internal reflection, grazing and normal incidence,
// every quadrant of sincos, every wedge of the disc and its centre).
TEST(Microfacet, KernelsGiveALaneAndABatchTheSameBits) {
    std::mt19937 rng(31);
    std::uniform_real_distribution<float> U(0, 1);
    const int n = 4096;
    std::vector<float> a(n), ux(n), uy(n), x(n);
    for (int k = 0; k < n; ++k) {
        a[k] = 2.4f * U(rng) - 1.2f;  // cosines, and beyond [-1, 1] (clamped)
        ux[k] = U(rng);
        uy[k] = U(rng);
        x[k] = 8 * kPi * (U(rng) - 0.5f);  // sincos over [-4π, 4π]
    }
    const float edges[] = {-1.0f, -0.5f, 0.0f, 1e-7f, 0.5f, 1.0f};
    for (int k = 0; k < 6; ++k) a[k] = edges[k];
    ux[2] = uy[2] = 0.5f;  // the disc's centre
    x[3] = 0;
    auto same = [](float p, float q) { return std::memcmp(&p, &q, sizeof p) == 0; };
    for (int k = 0; k < n; k += 8) {
        const simd::f8 c = simd::load(&a[k]);
        for (float eta : {1.0001f, 1.31f, 1.5f, 2.4f}) {
            const simd::f8 f = fresnel_dielectric(c, eta);
            for (int l = 0; l < 8; ++l)
                ASSERT_TRUE(same(f[l], fresnel_dielectric(a[k + l], eta))) << "eta " << eta << " cos " << a[k + l];
        }
        for (float alpha : {1e-4f, 0.09f, 0.5f, 1.0f}) {
            const GGX g(alpha);
            const simd::f8 d = g.D(c), lam = g.lambda(c);
            for (int l = 0; l < 8; ++l) {
                const glm::vec3 w(0, 0, a[k + l]);
                ASSERT_TRUE(same(d[l], g.D(w)) && same(lam[l], g.lambda(w))) << "alpha " << alpha << " cos " << a[k + l];
            }
        }
        simd::f8 sn, cs, px, py;
        simd::sincos(simd::load(&x[k]), &sn, &cs);
        simd::concentric_disk(simd::load(&ux[k]), simd::load(&uy[k]), &px, &py);
        for (int l = 0; l < 8; ++l) {
            float s1, c1;
            fast::sincos(x[k + l], &s1, &c1);
            const glm::vec2 p = sample_concentric_disk({ux[k + l], uy[k + l]});
            ASSERT_TRUE(same(sn[l], s1) && same(cs[l], c1)) << "x " << x[k + l];
            ASSERT_TRUE(same(px[l], p.x) && same(py[l], p.y)) << "u " << ux[k + l] << " " << uy[k + l];
        }
    }
}
