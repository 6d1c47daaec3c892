// render_frame: tiles of 16×16 pixels rendered in parallel by oneTBB. Each
// pixel's samples run in order in one task and its random numbers depend
// only on (pixel, sample, seed), so the film is bit-identical for any thread
// count. Camera samples use filter importance sampling (filter.h): per-pixel
// means and variances are those of independent samples.
// Film layers: beauty R,G,B = mean of the finite samples; variance R,G,B =
// their sample variance divided by n (variance of the mean: the standard
// error² statistics tests need); spp.count = n; albedo, normal (first-hit
// shading normal), depth (distance from the camera to the first hit, +inf
// where nothing was hit) averaged over the samples that hit; object_id of
// the first sample that hit. NaN/Inf samples are counted, not accumulated.
#include "render/api.h"
#include "render/camera.h"
#include "render/filter.h"
#include "render/frame_scene.h"
#include "render/integrator.h"
#include "render/sampler.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <xmmintrin.h>
#include <pmmintrin.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace snowfx::render {
namespace {

constexpr int kTile = 16;

struct Layers {
    std::vector<float>* beauty; std::vector<float>* variance; std::vector<float>* spp;
    std::vector<float>* albedo; std::vector<float>* normal; std::vector<float>* depth; std::vector<float>* id;
};

}  // namespace

Film render_frame(const FrameJob& job) {
    if (!job.scene || !job.geometry) throw std::runtime_error("render_frame: no scene or geometry");
    const RenderSettings& rs = job.scene->render;
    const int W = rs.width, H = rs.height;
    if (W <= 0 || H <= 0) throw std::runtime_error("render_frame: image size must be positive");
    if (job.spp <= 0) throw std::runtime_error("render_frame: spp must be positive");
    const auto t0 = std::chrono::steady_clock::now();

    std::unique_ptr<FrameScene> fs = build_frame_scene(*job.scene, *job.geometry);
    const Camera camera(job.camera, W, H);
    const Filter filter(rs.filter, float(rs.filter_radius));

    Film film;
    film.width = W;
    film.height = H;
    auto layer = [&](const std::string& name, std::vector<std::string> ch) {
        Film::Layer& l = film.layers[name];
        l.channels = std::move(ch);
        l.data.assign(size_t(W) * H * l.channels.size(), 0.0f);
        return &l.data;
    };
    Layers L{layer("beauty", {"R", "G", "B"}), layer("variance", {"R", "G", "B"}), layer("spp", {"count"}),
             layer("albedo", {"R", "G", "B"}), layer("normal", {"X", "Y", "Z"}), layer("depth", {"Z"}),
             layer("object_id", {"id"})};

    // Setup ends here: "render_seconds" below is the tracing time alone.
    const auto t_built = std::chrono::steady_clock::now();
    const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
    const int n_tiles = tiles_x * tiles_y;
    std::atomic<uint64_t> nan_count{0}, inf_count{0}, rays{0};
    std::atomic<int> tiles_done{0};
    std::atomic<bool> cancelled{false};
    std::mutex progress_mutex;

    auto render_tile = [&](int tile) {
        // Denormals are slow and never needed: flush them in every render thread.
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
        uint64_t tile_nan = 0, tile_inf = 0, tile_rays = 0;
        for (int y = y0; y < std::min(y0 + kTile, H); ++y) {
            if (job.cancel && job.cancel->load()) { cancelled = true; break; }
            for (int x = x0; x < std::min(x0 + kTile, W); ++x) {
                Sampler sampler(uint32_t(x), uint32_t(y), 0, job.seed);
                double mean[3] = {0, 0, 0}, m2[3] = {0, 0, 0};
                double alb[3] = {0, 0, 0}, nrm[3] = {0, 0, 0}, depth_sum = 0;
                int n = 0, n_hit = 0;
                uint32_t object_id = 0;
                for (int s = 0; s < job.spp; ++s) {
                    sampler.start_sample(uint32_t(s));
                    const glm::vec2 off = filter.sample(sampler.get2d());
                    const glm::vec2 lens = sampler.get2d();
                    const float time = sampler.get1d();
                    const Ray ray = camera.generate(glm::vec2(x + 0.5f, y + 0.5f) + off, lens, time);
                    const PathResult pr = trace_path(*fs, ray, sampler, rs.max_depth);
                    tile_rays += pr.rays;
                    const glm::vec3 v = pr.L;
                    if (std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z)) { ++tile_nan; continue; }
                    if (std::isinf(v.x) || std::isinf(v.y) || std::isinf(v.z)) { ++tile_inf; continue; }
                    ++n;
                    for (int c = 0; c < 3; ++c) {  // Welford: stable mean and sum of squares
                        const double d = v[c] - mean[c];
                        mean[c] += d / n;
                        m2[c] += d * (v[c] - mean[c]);
                    }
                    if (pr.hit) {
                        if (n_hit == 0) object_id = pr.object_id;
                        ++n_hit;
                        for (int c = 0; c < 3; ++c) { alb[c] += pr.albedo[c]; nrm[c] += pr.normal[c]; }
                        depth_sum += pr.depth;
                    }
                }
                const size_t p = size_t(y) * W + x;
                for (int c = 0; c < 3; ++c) {
                    (*L.beauty)[3 * p + c] = float(mean[c]);
                    (*L.variance)[3 * p + c] = n > 1 ? float(m2[c] / (n - 1) / n) : 0.0f;  // variance of the mean
                    (*L.albedo)[3 * p + c] = n_hit ? float(alb[c] / n_hit) : 0.0f;
                }
                glm::vec3 nn(nrm[0], nrm[1], nrm[2]);
                if (glm::dot(nn, nn) > 0) nn = glm::normalize(nn);
                for (int c = 0; c < 3; ++c) (*L.normal)[3 * p + c] = nn[c];
                (*L.depth)[p] = n_hit ? float(depth_sum / n_hit) : INFINITY;
                (*L.spp)[p] = float(n);
                (*L.id)[p] = float(object_id);
            }
        }
        nan_count += tile_nan;
        inf_count += tile_inf;
        rays += tile_rays;
        const int done = ++tiles_done;
        if (job.progress) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            job.progress(double(done) / n_tiles);
        }
    };

    tbb::task_arena arena(job.threads > 0 ? job.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, n_tiles, 1), [&](const tbb::blocked_range<int>& r) {
            for (int t = r.begin(); t != r.end(); ++t) {
                if (job.cancel && job.cancel->load()) { cancelled = true; return; }
                render_tile(t);
            }
        });
    });

    film.partial = cancelled.load();
    film.nan_samples = nan_count;
    film.inf_samples = inf_count;
    film.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    film.metadata["snowfx:spp"] = std::to_string(job.spp);
    film.metadata["snowfx:seed"] = std::to_string(job.seed);
    film.metadata["snowfx:frame"] = std::to_string(job.frame);
    film.metadata["snowfx:partial"] = film.partial ? "1" : "0";
    film.metadata["snowfx:nan_samples"] = std::to_string(film.nan_samples);
    film.metadata["snowfx:inf_samples"] = std::to_string(film.inf_samples);
    film.metadata["snowfx:rays"] = std::to_string(rays.load());
    film.metadata["snowfx:seconds"] = std::to_string(film.seconds);
    film.metadata["snowfx:build_seconds"] = std::to_string(std::chrono::duration<double>(t_built - t0).count());
    film.metadata["snowfx:render_seconds"] =
        std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_built).count());
    film.metadata["snowfx:filter"] = rs.filter;
    film.metadata["snowfx:max_depth"] = std::to_string(rs.max_depth);
    return film;
}

}  // namespace snowfx::render
