#include "render/geometry/disc_points.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace snowfx::render {

namespace {
constexpr float kMachEps = std::numeric_limits<float>::epsilon() * 0.5f;
constexpr float gamma(int n) { return (n * kMachEps) / (1 - n * kMachEps); }
}  // namespace

RTCGeometry make_disc_points(RTCDevice device, const DiscSet& ds) {
    const uint32_t steps = std::max(1u, ds.motion_steps);
    const size_t n = ds.count();
    if (ds.xyzr.size() != n * steps || ds.normals.size() != n * steps)
        throw std::runtime_error("disc set '" + ds.name + "': expected " + std::to_string(n * steps) +
                                 " centres and normals");
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT);
    rtcSetGeometryTimeStepCount(g, steps);
    for (uint32_t s = 0; s < steps; ++s) {
        auto* v = static_cast<glm::vec4*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, s, RTC_FORMAT_FLOAT4, sizeof(glm::vec4), n));
        auto* nb = static_cast<float*>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_NORMAL, s, RTC_FORMAT_FLOAT3, 3 * sizeof(float), n));
        for (size_t i = 0; i < n; ++i) {
            v[i] = ds.xyzr[i * steps + s];
            const glm::vec3& nn = ds.normals[i * steps + s];
            nb[3 * i] = nn.x;
            nb[3 * i + 1] = nn.y;
            nb[3 * i + 2] = nn.z;
        }
    }
    rtcCommitGeometry(g);
    return g;
}

void disc_at(const DiscSet& ds, uint32_t prim, float time, glm::vec3* c, float* r, glm::vec3* n) {
    const uint32_t steps = std::max(1u, ds.motion_steps);
    const glm::vec4* x = &ds.xyzr[size_t(prim) * steps];
    const glm::vec3* nn = &ds.normals[size_t(prim) * steps];
    if (steps == 1) {
        *c = glm::vec3(x[0]);
        *r = x[0].w;
        *n = nn[0];
        return;
    }
    const float f = std::clamp(time, 0.0f, 1.0f) * float(steps - 1);
    const uint32_t i = std::min(uint32_t(f), steps - 2);
    const float w = f - float(i);
    const glm::vec4 xi = x[i] * (1 - w) + x[i + 1] * w;
    *c = glm::vec3(xi);
    *r = xi.w;
    const glm::vec3 ni = nn[i] * (1 - w) + nn[i + 1] * w;
    const float len = glm::length(ni);
    *n = len > 0 ? ni / len : nn[i];
}

void disc_hit(const DiscSet& ds, uint32_t prim, const Ray& ray, float t, SurfaceHit* h) {
    glm::vec3 c, n;
    float r;
    disc_at(ds, prim, ray.time, &c, &r, &n);
    // The point along the ray, moved onto the plane through c (pbrt re-projects likewise).
    glm::vec3 p = ray.o + ray.d * t;
    p -= glm::dot(p - c, n) * n;
    h->p = p;
    h->p_error = gamma(6) * (glm::abs(p) + glm::abs(c) + glm::vec3(r));
    h->ng = h->ns = n;
    const glm::vec3 d = p - c;
    h->uv = {std::clamp(0.5f + 0.5f * d.x / std::max(r, 1e-30f), 0.0f, 1.0f),
             std::clamp(0.5f + 0.5f * d.z / std::max(r, 1e-30f), 0.0f, 1.0f)};
    h->prim_id = prim;
    h->mesh = nullptr;
    h->bary = glm::vec2(0.0f);
}

}  // namespace snowfx::render
