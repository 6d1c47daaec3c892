// Camera::generate_many (eight pinhole rays at a time, the tile loop's camera
// rays) against Camera::generate ray by ray: origin, direction, tmax and time
// bit for bit, for cameras near the origin and 1e4 m out along every axis,
// looking along every axis (both signs) and obliquely, fields of view from 1°
// to 150°, odd and even resolutions, with and without a shutter interval,
// at film points on the frame's corners and edges, pixel centres, and
// filter offsets up to 2 px outside the frame.
#include "render/camera/camera.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

using namespace snowfx;
using namespace snowfx::render;

namespace {

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(CameraBatch, GenerateManyIsGenerateRayByRay) {
    const glm::dvec3 places[] = {{0, 1, 5}, {1e4, 2, 3}, {-1e4, 0.5, 7}, {3, 1e4, -2}, {2, -1e4, 1}, {-4, 3, 1e4},
                                 {5, -1, -1e4}};
    const glm::dvec3 looks[] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}, {0, 1, 1e-3}, {0, -1, 1e-3},
                                {0.6, -0.3, 0.74}, {-0.2, 0.9, -0.4}};
    const double fovs_deg[] = {1, 40, 90, 150};
    const int sizes[][2] = {{1280, 720}, {17, 9}, {1, 1}, {720, 1280}};
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), offset(-2.0f, 2.0f);
    constexpr int kN = 64;
    int cameras = 0, rays = 0;
    for (const glm::dvec3& at : places)
        for (const glm::dvec3& look : looks)
            for (double fov : fovs_deg)
                for (const auto& size : sizes)
                    for (bool shutter : {false, true}) {
                        CameraDesc d;
                        d.type = "pinhole";
                        d.position = at;
                        d.look_at = at + 3.0 * look;
                        d.up = std::abs(look.y) > 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
                        d.fov = fov * 3.14159265358979323846 / 180;
                        if (shutter) { d.shutter_open = 0; d.shutter_close = 0.5; }
                        const int W = size[0], H = size[1];
                        const Camera cam(d, W, H);
                        ASSERT_TRUE(cam.batches_rays());
                        float fx[kN], fy[kN], tu[kN];
                        // The frame's corners and edge midpoints, then random
                        // pixel centres with filter offsets.
                        const float fixed[][2] = {{0, 0}, {float(W), 0}, {0, float(H)}, {float(W), float(H)},
                                                  {0.5f * W, 0}, {0, 0.5f * H}, {0.5f * W, 0.5f * H}, {float(W), 0.5f * H}};
                        for (int k = 0; k < kN; ++k) {
                            if (k < 8) {
                                fx[k] = fixed[k][0];
                                fy[k] = fixed[k][1];
                            } else {
                                fx[k] = float(int(unit(rng) * W)) + 0.5f + offset(rng);
                                fy[k] = float(int(unit(rng) * H)) + 0.5f + offset(rng);
                            }
                            tu[k] = unit(rng);
                        }
                        Ray out[kN];
                        cam.generate_many(kN, fx, fy, tu, out);
                        for (int k = 0; k < kN; ++k) {
                            const Ray r = cam.generate(glm::vec2(fx[k], fy[k]), glm::vec2(0.5f), tu[k]);
                            for (int c = 0; c < 3; ++c) {
                                ASSERT_TRUE(same_bits(out[k].o[c], r.o[c])) << "origin " << c << " ray " << k;
                                ASSERT_TRUE(same_bits(out[k].d[c], r.d[c]))
                                    << "direction " << c << " ray " << k << ": " << out[k].d[c] << " vs " << r.d[c]
                                    << " (camera at " << at.x << "," << at.y << "," << at.z << ", fov " << fov
                                    << ", " << W << "x" << H << ")";
                            }
                            ASSERT_TRUE(same_bits(out[k].tmax, r.tmax));
                            ASSERT_TRUE(same_bits(out[k].time, r.time)) << "time of ray " << k;
                            ++rays;
                        }
                        ++cameras;
                    }
    EXPECT_EQ(cameras, 7 * 8 * 4 * 4 * 2);
    EXPECT_EQ(rays, cameras * kN);
}

// Only a perspective camera without a lens takes the batch; the others keep generate().
TEST(CameraBatch, OnlyAPinholeBatchesRays) {
    CameraDesc d;
    EXPECT_TRUE(Camera(d, 64, 32).batches_rays());
    d.type = "thin_lens";
    d.aperture = 0.01;
    EXPECT_FALSE(Camera(d, 64, 32).batches_rays());
    d.aperture = 0;
    d.type = "orthographic";
    EXPECT_FALSE(Camera(d, 64, 32).batches_rays());
    d.type = "environment";
    EXPECT_FALSE(Camera(d, 64, 32).batches_rays());
}
