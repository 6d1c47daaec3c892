// render_frame: tiles of 16×16 pixels rendered in parallel by oneTBB. Each
// pixel's samples run in order in one task and its random numbers depend
// only on (pixel, sample, seed), so the film is bit-identical for any thread
// count. Camera samples use filter importance sampling (filter.h): every
// sample has weight 1, so a pixel is a plain mean of its samples. The shutter
// time is stratified jointly with the film position (Sampler::get_third).
// A tile runs its sample passes over all its pixels, each pass one batch of
// 256 paths for the wavefront path tracer (integrator.h): lanes are the
// pixels block by block, so the camera rays of each 4×4 pixel block are
// intersected as one coherent Embree packet (2.6× the single-ray rate on the
// dragon, bench_render_packets), and so are their first hits' shadow rays
// towards the sun. A pixel keeps its own sampler across passes, so its
// sample sequence and the film are the same as tracing each pixel alone.
// Film layers: beauty R,G,B = mean of the finite samples; variance R,G,B =
// the variance of that mean estimated from the spread of the means of the
// pixel's independent sample-sequence replicas (RenderSettings::replicas,
// sampler.h: honest for stratified QMC samples, whose plain sample variance
// / n overstates the error; the standard error² statistics tests need;
// "snowfx:replicas" in the metadata gives its degrees of freedom);
// spp.count = n; albedo, normal (first-hit
// shading normal), depth (distance from the camera to the first hit, +inf
// where nothing was hit) averaged over the samples that hit; object_id of
// the first sample that hit. NaN/Inf samples are counted, not accumulated.
//
// Checkpoint/resume: a (tile, row) segment of 16 pixels is the unit of
// completion. A worker writes a finished tile's pixels segment by segment,
// marking each done with a release store; a snapshot (periodic checkpoint,
// or the partial film after a cancel) copies only segments it sees done
// with an acquire load, so it never reads a pixel being written. A cancelled
// tile writes nothing. Snapshots carry a "checkpoint" layer: done
// (1: the pixel is complete) and nan (its NaN sample count; its Inf count is
// spp - spp.count - nan). Resuming copies the done pixels verbatim and renders
// the rest; pixels are independent and deterministic, so the resumed film is
// bit-identical to an uninterrupted one.
#include "render/api.h"
#include "render/camera/camera.h"
#include "render/sampling/filter.h"
#include "render/frame_scene.h"
#include "render/perf/huge_pages.h"
#include "render/integrator/frame_film.h"
#include "render/integrator/integrator.h"
#include "render/sampling/sampler.h"
#include "render/perf/sampler_batch.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <xmmintrin.h>
#include <pmmintrin.h>

#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <cstring>
#include <type_traits>
#include <stdexcept>

namespace snowfx::render {
namespace {

constexpr int kTile = 16;
constexpr int kBlock = 4;  // camera rays of kBlock×kBlock pixels form one packet
static_assert(kBlock * kBlock == RenderGeometry::kPacket && kTile % kBlock == 0, "tiles split into packets");

// One pixel's running sums over its samples, per replica of its sample
// sequence (sampler.h). Trivial (no member initialisers): a tile's 256 are
// zeroed by one memset (TileWork::start).
struct PixelSums {
    double sum[kMaxReplicas][3];  // per replica: sum of its finite samples
    int count[kMaxReplicas];
    double mean[3], m2[3];        // Welford over all samples (the variance of one replica)
    double alb[3], nrm[3], depth_sum;
    int n, n_hit, n_nan;
    uint32_t object_id;

    // Accumulates one sample of `replica`; returns 1 if it was infinite (not accumulated).
    int add(const PathResult& pr, uint32_t replica) {
        const glm::vec3 v = pr.L;
        if (std::isnan(v.x) || std::isnan(v.y) || std::isnan(v.z)) { ++n_nan; return 0; }
        if (std::isinf(v.x) || std::isinf(v.y) || std::isinf(v.z)) return 1;
        ++n;
        ++count[replica];
        const double inv_n = 1.0 / n;
        for (int c = 0; c < 3; ++c) {
            sum[replica][c] += v[c];
            const double d = v[c] - mean[c];  // Welford: stable mean and sum of squares
            mean[c] += d * inv_n;
            m2[c] += d * (v[c] - mean[c]);
        }
        if (pr.hit) {
            if (n_hit == 0) object_id = pr.object_id;
            ++n_hit;
            for (int c = 0; c < 3; ++c) { alb[c] += pr.albedo[c]; nrm[c] += pr.normal[c]; }
            depth_sum += pr.depth;
        }
        return 0;
    }

    // The pixel mean (all finite samples) and the variance of that mean from
    // the spread of the replicas' means: with replica weights w_r = n_r / n,
    // Var = K/(K-1) Σ w_r² (m_r - m)² over the K replicas that have samples
    // (for equal counts the textbook Σ (m_r - m)² / (K (K - 1))). With one
    // replica, the samples' variance / n: an upper bound for stratified samples.
    void mean_and_variance(int replicas, double out_mean[3], double var[3]) const {
        const double inv_n = n ? 1.0 / n : 0.0;
        int k = 0;
        for (int r = 0; r < kMaxReplicas; ++r) k += count[r] > 0;
        for (int c = 0; c < 3; ++c) {
            out_mean[c] = mean[c];
            if (replicas == 1) {
                var[c] = n > 1 ? m2[c] / (double(n - 1) * n) : 0.0;
                continue;
            }
            double spread = 0;
            for (int r = 0; r < kMaxReplicas; ++r) {
                if (!count[r]) continue;
                const double w = count[r] * inv_n, d = sum[r][c] / count[r] - mean[c];
                spread += w * w * d * d;
            }
            var[c] = k > 1 ? spread * k / (k - 1) : 0.0;
        }
    }
};
static_assert(std::is_trivial_v<PixelSums>, "zeroed by memset");

constexpr int kLanes = kTile * kTile;

// A render thread's tile workspace, built once and reused for all its
// tiles: the path tracer's batch state, and per pixel of a tile (slot =
// local y * kTile + local x) its sampler and sums, per lane of the tile's
// path batch its camera ray and result. Lanes go block by block: lane =
// block * 16 + k is pixel (bx + k % 4, by + k / 4) of block (bx, by), so the
// camera rays of each 4×4 block are one packet. Kept per thread, not built
// on the stack per tile (what that cost: docs/renderer.md, "Measured choices").
struct TileWork {
    TileWork(const FrameScene& fs, int max_depth) : tracer(fs, max_depth), pixel_samplers(kLanes, Sampler(0, 0, 0, 0)) {
        for (int lane = 0; lane < kLanes; ++lane) {
            const int block = lane / (kBlock * kBlock), k = lane % (kBlock * kBlock);
            const int bx = (block % (kTile / kBlock)) * kBlock, by = (block / (kTile / kBlock)) * kBlock;
            lane_slot[lane] = (by + k / kBlock) * kTile + bx + k % kBlock;
            samplers[lane] = &pixel_samplers[size_t(lane_slot[lane])];
        }
    }
    // Prepares the tile at (x0, y0): sums zeroed, and the samplers of the
    // pixels with todo_pixel(x, y) (inside the image, not resumed) at sample 0.
    template <class Todo>
    void start(int x0, int y0, uint64_t seed, uint32_t replicas, Todo&& todo_pixel) {
        std::memset(sums, 0, sizeof sums);
        for (int y = y0; y < y0 + kTile; ++y)
            for (int x = x0; x < x0 + kTile; ++x) {
                const int slot = (y - y0) * kTile + (x - x0);
                todo[slot] = todo_pixel(x, y);
                if (todo[slot]) pixel_samplers[size_t(slot)] = Sampler(uint32_t(x), uint32_t(y), 0, seed, replicas);
            }
    }

    PathTracer tracer;
    std::vector<Sampler> pixel_samplers;  // per slot
    PixelSums sums[kLanes];               // per slot
    bool todo[kLanes];                    // per slot
    int lane_slot[kLanes];                // per lane: its pixel's slot
    Sampler* samplers[kLanes];            // per lane: its pixel's sampler
    // Per lane, rewritten every sample pass.
    Ray camera_rays[kLanes];
    bool active[kLanes];
    PathResult results[kLanes];
    Sampler* active_samplers[kLanes];
    glm::vec2 filter_u[kLanes];
    // Per lane, the camera ray's film point and time (Camera::generate_many);
    // inactive lanes keep old values, their rays are not traced.
    float film_x[kLanes] = {}, film_y[kLanes] = {}, time_u[kLanes] = {};
};


// The frame being rendered: its film, and what the tile workers, the
// snapshots and the final metadata share.
struct FrameState {
    FrameState(const FrameJob& j, int w, int h)
        : job(j), W(w), H(h), tiles_x((w + kTile - 1) / kTile), n_pixels(size_t(w) * h), film(empty_film(w, h)),
          resumed(j.resume ? n_pixels : 0, 0), segment_done(new std::atomic<uint8_t>[size_t(h) * tiles_x]) {
        assign_on_huge_pages(nan_per_pixel, n_pixels, 0.0f);
        for (size_t i = 0; i < size_t(H) * tiles_x; ++i) segment_done[i].store(0, std::memory_order_relaxed);
    }
    const FrameJob& job;
    const int W, H, tiles_x;
    const size_t n_pixels;
    Film film;
    std::vector<float> nan_per_pixel;
    std::vector<uint8_t> resumed;  // per pixel (when resuming): copied from the checkpoint
    size_t resumed_pixels = 0;
    uint64_t resumed_nan = 0, resumed_inf = 0;
    // One flag per (tile column, row) segment: set (release) once its pixels are written.
    std::unique_ptr<std::atomic<uint8_t>[]> segment_done;
    std::atomic<uint64_t> nan_count{0}, inf_count{0}, rays{0};
    std::atomic<size_t> pixels_done{0};
    std::atomic<bool> cancelled{false};
    std::mutex progress_mutex;
};

// Resume: copies the checkpoint's done pixels into the film; they are never rendered.
void copy_resumed_pixels(FrameState& st) {
    const Film& r = *st.job.resume;
    const size_t n_pixels = st.n_pixels;
    if (r.width != st.W || r.height != st.H)
        throw std::runtime_error("render_frame: resume film is " + std::to_string(r.width) + "x" +
                                 std::to_string(r.height) + ", the frame " + std::to_string(st.W) + "x" +
                                 std::to_string(st.H));
    for (const LayerSpec& s : film_layers())
        for (const std::string& c : s.channels) channel_index(r, s.name, c);
    const int done_c = channel_index(r, "checkpoint", "done"), nan_c = channel_index(r, "checkpoint", "nan");
    const int count_c = channel_index(r, "spp", "count");
    const Film::Layer& ck = r.layers.at("checkpoint");
    const Film::Layer& counts = r.layers.at("spp");
    for (const auto& [name, l] : r.layers)
        if (l.data.size() != n_pixels * l.channels.size())
            throw std::runtime_error("render_frame: resume film layer \"" + name + "\" has the wrong size");
    const PixelCopier copier(r, st.film);
    for (size_t p = 0; p < n_pixels; ++p) {
        const size_t nc = ck.channels.size();
        if (ck.data[p * nc + size_t(done_c)] != 1.0f) continue;
        copier.copy(p);
        const float nan = std::max(0.0f, ck.data[p * nc + size_t(nan_c)]);
        const float n = counts.data[p * counts.channels.size() + size_t(count_c)];
        st.nan_per_pixel[p] = nan;
        st.resumed[p] = 1;
        ++st.resumed_pixels;
        st.resumed_nan += uint64_t(nan);
        st.resumed_inf += uint64_t(std::max(0.0f, float(st.job.spp) - n - nan));
    }
}

// The completed pixels only (resumed ones, and segments seen done), with
// the "checkpoint" layer. Safe to call while workers run.
Film snapshot(const FrameState& st) {
    const int W = st.W, H = st.H;
    Film snap = empty_film(W, H);
    const PixelCopier copier(st.film, snap);
    Film::Layer& ck = snap.layers["checkpoint"];
    ck.channels = {"done", "nan"};
    ck.data.assign(st.n_pixels * 2, 0.0f);
    size_t done = 0;
    auto take = [&](size_t p, size_t count) {
        copier.copy(p, count);
        for (size_t q = p; q < p + count; ++q) {
            ck.data[2 * q] = 1.0f;
            ck.data[2 * q + 1] = st.nan_per_pixel[q];
        }
        done += count;
    };
    for (int y = 0; y < H; ++y)
        for (int tx = 0; tx < st.tiles_x; ++tx) {
            const size_t p0 = size_t(y) * W + size_t(tx) * kTile;
            const size_t count = size_t(std::min(kTile, W - tx * kTile));
            if (st.segment_done[size_t(y) * st.tiles_x + tx].load(std::memory_order_acquire)) {
                take(p0, count);
            } else if (st.job.resume) {
                for (size_t p = p0; p < p0 + count; ++p)
                    if (st.resumed[p]) take(p, 1);
            }
        }
    identity_metadata(st.job, snap);
    snap.partial = true;
    snap.metadata["snowfx:partial"] = "1";
    snap.metadata["snowfx:done_pixels"] = std::to_string(done);
    return snap;
}

// This thread's CPU time (ns): bench_render --ab times tiles with it.
uint64_t thread_cpu_ns() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return uint64_t(t.tv_sec) * 1000000000u + uint64_t(t.tv_nsec);
}

// Renders tiles of the frame: one tile workspace (path tracer included)
// per thread, reused across its tiles.
class TileRenderer {
public:
    TileRenderer(FrameState& st, const FrameScene& fs, const Camera& camera, const Filter& filter, uint32_t replicas)
        : st_(st), fs_(fs), camera_(camera), filter_(filter), replicas_(replicas) {}

    void operator()(int tile) {
        // Denormals are slow and never needed: flush them in every render thread.
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        const int tx = tile % st_.tiles_x;
        const int x0 = tx * kTile, y0 = (tile / st_.tiles_x) * kTile;
        const int x1 = std::min(x0 + kTile, st_.W), y1 = std::min(y0 + kTile, st_.H);
        std::unique_ptr<TileWork>& local_work = workspaces_.local();
        if (!local_work) {
            local_work = std::make_unique<TileWork>(fs_, st_.job.scene->render.max_depth);
            local_work->tracer.set_pixel_spread(camera_.pixel_spread());
        }
        TileWork& w = *local_work;
        // bench_render --ab (integrator.h): the variant this tile runs, its time.
        const bool ab_tiles = g_ab.checkerboard;
        const int ab_label = g_ab.frame_variant ^ (ab_tiles ? (tx + tile / st_.tiles_x) & 1 : 0);
        t_ab_variant = g_ab.a_only ? 0 : ab_label;
        const uint64_t ab_ns0 = ab_tiles ? thread_cpu_ns() : 0;
        uint64_t tile_inf = 0, tile_rays = 0;
        if (!sample_passes(w, x0, y0, x1, y1, &tile_inf, &tile_rays)) return;  // incomplete: none is written
        uint64_t tile_nan = 0;
        const size_t tile_pixels = write_pixels(w, tx, x0, y0, x1, y1, &tile_nan);
        if (ab_tiles) g_ab.ns[ab_label] += thread_cpu_ns() - ab_ns0;
        st_.nan_count += tile_nan;
        st_.inf_count += tile_inf;
        st_.rays += tile_rays;
        const size_t done = st_.pixels_done += tile_pixels;
        if (st_.job.progress) {
            std::lock_guard<std::mutex> lock(st_.progress_mutex);
            st_.job.progress(double(done) / double(st_.n_pixels));
        }
    }

private:
    // Sample passes run over the whole tile so that the camera rays of each
    // 4×4 block are traced as one packet; each pixel still sees its samples
    // in order, with the same random numbers. False: cancelled.
    bool sample_passes(TileWork& w, int x0, int y0, int x1, int y1, uint64_t* tile_inf, uint64_t* tile_rays) {
        const FrameJob& job = st_.job;
        const int W = st_.W;
        w.start(x0, y0, job.seed, replicas_,
                [&](int x, int y) { return x < x1 && y < y1 && !(job.resume && st_.resumed[size_t(y) * W + x]); });
        for (int s = 0; s < job.spp; ++s) {
            if (job.cancel && job.cancel->load()) {
                st_.cancelled = true;
                return false;
            }
            // The filter dimensions of all active lanes drawn at once (sampler_batch.h).
            int n_active = 0;
            for (int lane = 0; lane < kLanes; ++lane) {
                w.active[lane] = w.todo[w.lane_slot[lane]];
                if (!w.active[lane]) continue;
                w.samplers[lane]->start_sample(uint32_t(s));
                w.active_samplers[n_active++] = w.samplers[lane];
            }
            draw_2d(n_active, w.active_samplers, w.filter_u);
            // A pinhole's rays eight at a time after the loop (Camera::generate_many).
            const bool batch_rays = camera_.batches_rays();
            for (int lane = 0, j = 0; lane < kLanes; ++lane) {
                if (!w.active[lane]) continue;
                const int slot = w.lane_slot[lane];
                Sampler& sampler = *w.samplers[lane];
                const glm::vec2 off = filter_.sample(w.filter_u[j++]);
                // Dimensions a pinhole / a still camera does not read are skipped, not drawn.
                glm::vec2 lens(0.5f);
                if (camera_.has_lens()) lens = sampler.get2d();
                else sampler.skip(2);
                // The shutter time: the film pair's third Sobol coordinate, so
                // a pixel's samples are stratified in (x, y, time) together
                // (small moving flakes: their streaks converge faster); its
                // own dimension is kept so later dimensions stay where they were.
                float time = 0;
                if (camera_.has_motion()) time = sampler.get_third(0);
                sampler.skip(1);
                const glm::vec2 film = glm::vec2(x0 + slot % kTile + 0.5f, y0 + slot / kTile + 0.5f) + off;
                if (batch_rays) {
                    w.film_x[lane] = film.x;
                    w.film_y[lane] = film.y;
                    w.time_u[lane] = time;
                } else {
                    w.camera_rays[lane] = camera_.generate(film, lens, time);
                }
            }
            static_assert(kLanes % 8 == 0);
            if (batch_rays) camera_.generate_many(kLanes, w.film_x, w.film_y, w.time_u, w.camera_rays);
            w.tracer.trace(kLanes, w.camera_rays, w.active, w.samplers, true, w.results);
            for (int lane = 0; lane < kLanes; ++lane) {
                if (!w.active[lane]) continue;
                *tile_rays += w.results[lane].rays;
                *tile_inf += w.sums[w.lane_slot[lane]].add(w.results[lane], w.samplers[lane]->replica_of(uint32_t(s)));
            }
        }
        return true;
    }

    // Writes the tile's finished pixels to the film, each (tile, row)
    // segment marked done once written. Returns the pixels written.
    size_t write_pixels(const TileWork& w, int tx, int x0, int y0, int x1, int y1, uint64_t* tile_nan) {
        Film& film = st_.film;
        std::vector<float>& beauty = film.layers["beauty"].data;
        std::vector<float>& variance = film.layers["variance"].data;
        std::vector<float>& albedo = film.layers["albedo"].data;
        std::vector<float>& normal = film.layers["normal"].data;
        std::vector<float>& depth = film.layers["depth"].data;
        std::vector<float>& spp = film.layers["spp"].data;
        std::vector<float>& id = film.layers["object_id"].data;
        const int W = st_.W;
        // The film rows the tile writes are cold (8 arrays, 59 MB in all):
        // their cache lines are all requested first, so that the misses
        // overlap instead of the stores waiting for them one by one
        // (measured: docs/renderer.md, "Measured choices").
        auto prefetch = [](const float* from, const float* to) {  // for writing, every line of [from, to)
            for (const char* a = reinterpret_cast<const char*>(from); a < reinterpret_cast<const char*>(to); a += 64)
                __builtin_prefetch(a, 1);
            __builtin_prefetch(to - 1, 1);
        };
        for (int y = y0; y < y1; ++y) {
            const size_t p0 = size_t(y) * W + size_t(x0), p1 = size_t(y) * W + size_t(x1);
            for (std::vector<float>* l : {&beauty, &variance, &albedo, &normal})
                prefetch(l->data() + 3 * p0, l->data() + 3 * p1);
            for (std::vector<float>* l : {&depth, &spp, &id, &st_.nan_per_pixel})
                prefetch(l->data() + p0, l->data() + p1);
        }
        size_t tile_pixels = 0;
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                const int slot = (y - y0) * kTile + (x - x0);
                if (!w.todo[slot]) continue;
                const PixelSums& ps = w.sums[slot];
                const size_t p = size_t(y) * W + x;
                double mean[3], var[3];
                ps.mean_and_variance(int(replicas_), mean, var);
                const double inv_hit = ps.n_hit ? 1.0 / ps.n_hit : 0.0;
                for (int c = 0; c < 3; ++c) {
                    beauty[3 * p + c] = float(mean[c]);
                    variance[3 * p + c] = float(var[c]);
                    albedo[3 * p + c] = float(ps.alb[c] * inv_hit);
                }
                glm::vec3 nn(ps.nrm[0], ps.nrm[1], ps.nrm[2]);
                if (glm::dot(nn, nn) > 0) nn = glm::normalize(nn);
                for (int c = 0; c < 3; ++c) normal[3 * p + c] = nn[c];
                depth[p] = ps.n_hit ? float(ps.depth_sum * inv_hit) : INFINITY;
                spp[p] = float(ps.n);
                id[p] = float(ps.object_id);
                st_.nan_per_pixel[p] = float(ps.n_nan);
                *tile_nan += uint64_t(ps.n_nan);
                ++tile_pixels;
            }
            st_.segment_done[size_t(y) * st_.tiles_x + tx].store(1, std::memory_order_release);
        }
        return tile_pixels;
    }

    FrameState& st_;
    const FrameScene& fs_;
    const Camera& camera_;
    const Filter& filter_;
    const uint32_t replicas_;
    tbb::enumerable_thread_specific<std::unique_ptr<TileWork>> workspaces_;
};

// Runs every tile on job.threads threads, with periodic checkpoints while it runs.
void render_tiles(FrameState& st, TileRenderer& render_tile) {
    const FrameJob& job = st.job;
    const int n_tiles = st.tiles_x * ((st.H + kTile - 1) / kTile);
    // Only a snapshot with new pixels is passed on. A failing checkpoint
    // never fails the render: the callback reports its own errors.
    size_t last_written = st.resumed_pixels;
    PeriodicCheckpoint periodic(job.checkpoint ? job.checkpoint_seconds : 0, [&] {
        Film snap = snapshot(st);
        const size_t done = std::stoull(snap.metadata["snowfx:done_pixels"]);
        if (done == last_written) return;
        try {
            job.checkpoint(snap);
            last_written = done;
        } catch (...) {
        }
    });
    tbb::task_arena arena(job.threads > 0 ? job.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, n_tiles, 1), [&](const tbb::blocked_range<int>& r) {
            for (int t = r.begin(); t != r.end(); ++t) {
                if (job.cancel && job.cancel->load()) {
                    st.cancelled = true;
                    return;
                }
                render_tile(t);
            }
        });
    });
}  // the checkpoint thread has stopped here

}  // namespace

size_t film_channels() {
    size_t n = 0;
    for (const LayerSpec& s : film_layers()) n += s.channels.size();
    return n;
}

Film render_frame(const FrameJob& job) {
    if (!job.scene || !job.geometry) throw std::runtime_error("render_frame: no scene or geometry");
    const RenderSettings& rs = job.scene->render;
    const int W = rs.width, H = rs.height;
    if (W <= 0 || H <= 0) throw std::runtime_error("render_frame: image size must be positive");
    if (job.spp <= 0) throw std::runtime_error("render_frame: spp must be positive");
    const auto t0 = std::chrono::steady_clock::now();

    // 1. The frame's scene, camera and filter. Particle snowfall gets its
    // level of detail from a perspective camera (particle_lod.h);
    // orthographic and environment views draw every flake.
    ParticleView view;
    view.eye = glm::vec3(job.camera.position);
    const bool perspective = job.camera.type == "pinhole" || job.camera.type == "thin_lens";
    view.pixel_angle = perspective ? 2 * std::tan(float(job.camera.fov) * 0.5f) / float(H) : 0.0f;
    std::unique_ptr<FrameScene> fs = build_frame_scene(*job.scene, *job.geometry, &view);
    const Camera camera(job.camera, W, H);
    const Filter filter(rs.filter, float(rs.filter_radius));
    // Fewer samples than replicas: one sample each (still independent).
    const uint32_t replicas = uint32_t(std::clamp(std::min(rs.replicas, job.spp), 1, kMaxReplicas));

    // 2. The film, with a checkpoint's done pixels when resuming.
    FrameState st(job, W, H);
    if (job.resume) copy_resumed_pixels(st);
    st.pixels_done = st.resumed_pixels;

    // 3. The tiles. Setup ends here: "render_seconds" below is the tracing time alone.
    const auto t_built = std::chrono::steady_clock::now();
    const double cpu_built = process_cpu_seconds();
    if (job.progress && st.resumed_pixels) job.progress(double(st.resumed_pixels) / double(st.n_pixels));
    TileRenderer tiles(st, *fs, camera, filter, replicas);
    render_tiles(st, tiles);

    // 4. The result. Cancelled: the completed pixels only, resumable (workers have all joined).
    Film film = st.cancelled.load() ? snapshot(st) : std::move(st.film);
    film.partial = st.cancelled.load();
    film.nan_samples = st.resumed_nan + st.nan_count;
    film.inf_samples = st.resumed_inf + st.inf_count;
    film.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    identity_metadata(job, film);
    film.metadata["snowfx:partial"] = film.partial ? "1" : "0";
    film.metadata["snowfx:nan_samples"] = std::to_string(film.nan_samples);
    film.metadata["snowfx:inf_samples"] = std::to_string(film.inf_samples);
    film.metadata["snowfx:rays"] = std::to_string(st.rays.load());  // traced by this call (not the resumed pixels)
    film.metadata["snowfx:resumed_pixels"] = std::to_string(st.resumed_pixels);
    film.metadata["snowfx:seconds"] = std::to_string(film.seconds);
    film.metadata["snowfx:build_seconds"] = std::to_string(std::chrono::duration<double>(t_built - t0).count());
    film.metadata["snowfx:render_seconds"] =
        std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_built).count());
    // CPU time of the whole process (all threads) while tracing: on a shared
    // machine less disturbed by other jobs than the wall time (benchmarks).
    film.metadata["snowfx:render_cpu_seconds"] = std::to_string(process_cpu_seconds() - cpu_built);
    return film;
}

}  // namespace snowfx::render
