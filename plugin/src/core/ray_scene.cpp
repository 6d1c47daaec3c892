#include "core/ray_scene.h"

#include <embree3/rtcore.h>

#include <stdexcept>
#include <string>

namespace snowfx::plugin::core {
namespace {

// One Embree device for the plugin's lifetime (creating one is slow).
RTCDevice shared_device() {
    static RTCDevice device = [] {
        RTCDevice d = rtcNewDevice(nullptr);
        if (!d) throw std::runtime_error("Embree: rtcNewDevice failed (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
        return d;
    }();
    return device;
}

}  // namespace

struct RayScene::Impl {
    RTCScene scene = nullptr;
    uint32_t count = 0;
    bool committed = false;
};

RayScene::RayScene() : impl_(std::make_unique<Impl>()) {
    impl_->scene = rtcNewScene(shared_device());
    rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
}

RayScene::~RayScene() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
}

uint32_t RayScene::add_mesh(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices) {
    if (impl_->committed) throw std::logic_error("RayScene::add_mesh after commit");
    RTCDevice dev = shared_device();
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    const size_t nv = positions.size(), nt = indices.size() / 3;
    // Embree reads 16 bytes at the last vertex: one float of padding.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), nv + 1));
    for (size_t i = 0; i < nv; ++i) v[3 * i] = positions[i].x, v[3 * i + 1] = positions[i].y, v[3 * i + 2] = positions[i].z;
    v[3 * nv] = v[3 * nv + 1] = v[3 * nv + 2] = 0;
    auto* ix = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(uint32_t), nt));
    for (size_t i = 0; i < 3 * nt; ++i) ix[i] = indices[i];
    rtcCommitGeometry(g);
    uint32_t id = rtcAttachGeometry(impl_->scene, g);
    rtcReleaseGeometry(g);
    if (id != impl_->count) throw std::logic_error("RayScene: unexpected geometry id");
    return impl_->count++;
}

void RayScene::commit() {
    rtcCommitScene(impl_->scene);
    impl_->committed = true;
    RTCError e = rtcGetDeviceError(shared_device());
    if (e != RTC_ERROR_NONE) throw std::runtime_error("Embree: scene commit failed (error " + std::to_string(e) + ")");
}

bool RayScene::occluded(const glm::vec3& o, const glm::vec3& d, float tnear, float tfar) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay ray{};
    ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
    ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
    ray.tnear = tnear;
    ray.tfar = tfar;
    ray.mask = 0xffffffffu;
    ray.flags = 0;
    rtcOccluded1(impl_->scene, &ctx, &ray);
    return ray.tfar < 0;  // Embree sets tfar = -inf on a hit
}

void RayScene::occluded_fan(const glm::vec3& o, const glm::vec3* dirs, const uint8_t* active, size_t n, float tnear,
                            float tfar, uint8_t* blocked) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    // Incoherent, although the fan is coherent: Embree then traverses the
    // packet in its hybrid mode, which goes on with single rays once a few
    // lanes are left (most lanes of a fan stop early, on a hit or under a
    // sky the cone's edge already sees). Measured on the dragon's cover:
    // 1.37 -> 1.00 s for the occlusion stage, the same answers.
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    for (size_t b = 0; b < n; b += 8) {
        alignas(32) RTCRay8 ray;
        alignas(32) int valid[8];
        for (int k = 0; k < 8; ++k) {
            const size_t i = b + k;
            const bool on = i < n && active[i];
            valid[k] = on ? -1 : 0;
            const glm::vec3 d = on ? dirs[i] : glm::vec3(0, 1, 0);
            ray.org_x[k] = o.x, ray.org_y[k] = o.y, ray.org_z[k] = o.z;
            ray.dir_x[k] = d.x, ray.dir_y[k] = d.y, ray.dir_z[k] = d.z;
            ray.tnear[k] = tnear, ray.tfar[k] = tfar, ray.time[k] = 0;
            ray.mask[k] = 0xffffffffu, ray.id[k] = 0, ray.flags[k] = 0;
        }
        rtcOccluded8(valid, impl_->scene, &ctx, &ray);
        for (int k = 0; k < 8 && b + k < n; ++k) blocked[b + k] = valid[k] && ray.tfar[k] < 0;  // tfar = -inf on a hit
    }
}

RayHit RayScene::intersect(const glm::vec3& o, const glm::vec3& d, float tnear, float tfar) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
    rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->scene, &ctx, &rh);
    RayHit h;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
    h.hit = true;
    h.t = rh.ray.tfar;
    h.geometry = rh.hit.geomID;
    h.triangle = rh.hit.primID;
    h.u = rh.hit.u, h.v = rh.hit.v;
    h.geometric_normal = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
    return h;
}

}  // namespace snowfx::plugin::core
