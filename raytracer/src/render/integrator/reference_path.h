// The reference path integrator: the estimator the wavefront (integrator.h)
// computes, written as the textbook writes it (pbrt-v4's PathIntegrator::Li,
// Pharr, Jakob & Humphreys, "Physically Based Rendering", 4th ed., §13.4):
// one path at a time, one ray at a time, no batches, lanes or packets.
// It reads the same FrameScene (materials, lights, light selection pdfs,
// geometry) and calls the snow walk as the wavefront does, so the two are
// unbiased estimators of the same integral; their images agree in the mean
// (tests/render/test_reference_integrator.cpp), not bit for bit.
//
// It is a test-facing API, not a `snowfx render` option: it leaves out what
// only the production renderer has (distant snowfall hazes, which it refuses;
// pixel-cone footprints, so glints take their mean; AOVs, threads, tiles,
// checkpoints), and a user flag would promise images it does not make.
#pragma once

#include "render/api.h"
#include "render/frame_scene.h"
#include "render/sampling/sampler.h"

namespace snowfx::render {

// Radiance arriving at camera_ray.o along camera_ray.d (unit), from a path of
// at most max_depth scattering events (the wavefront's RenderSettings::max_depth).
// A NaN or infinite sample is returned as is (the caller counts it).
// fs must have no hazes.
glm::vec3 reference_li(const FrameScene& fs, const Ray& camera_ray, Sampler& sampler, int max_depth);

// The job's frame rendered with reference_li, on the calling thread: camera
// samples drawn as render_frame draws them (filter importance sampling, lens,
// shutter time). The film has the layers "beauty" (mean of the finite
// samples), "variance" (sample variance / count: the variance of that mean)
// and "spp", and counts NaN / infinite samples. Throws std::runtime_error for
// a scene with distant snowfall (hazes) or spp <= 0.
Film render_reference(const FrameJob& job);

}  // namespace snowfx::render
