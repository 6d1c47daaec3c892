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
#include "render/integrator/integrator.h"
#include "render/sampling/sampler.h"
#include "render/perf/sampler_batch.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <xmmintrin.h>
#include <pmmintrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <mutex>
#include <cstring>
#include <type_traits>
#include <stdexcept>
#include <thread>
#include <ctime>

namespace snowfx::render {
namespace {

constexpr int kTile = 16;
constexpr int kMaxReplicas = 8;  // RenderSettings::replicas is at most this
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
};

// The film's layers, in one table so rendering, snapshots and resuming agree.
struct LayerSpec { const char* name; std::vector<std::string> channels; };
const std::vector<LayerSpec>& film_layers() {
    static const std::vector<LayerSpec> specs = {
        {"beauty", {"R", "G", "B"}}, {"variance", {"R", "G", "B"}}, {"spp", {"count"}},   {"albedo", {"R", "G", "B"}},
        {"normal", {"X", "Y", "Z"}}, {"depth", {"Z"}},              {"object_id", {"id"}}};
    return specs;
}

Film empty_film(int W, int H) {
    Film film;
    film.width = W;
    film.height = H;
    for (const LayerSpec& s : film_layers()) {
        Film::Layer& l = film.layers[s.name];
        l.channels = s.channels;
        assign_on_huge_pages(l.data, size_t(W) * H * l.channels.size(), 0.0f);
    }
    return film;
}

// Index of `channel` in `layer` of `film`; throws naming what is missing.
int channel_index(const Film& film, const std::string& layer, const std::string& channel) {
    auto it = film.layers.find(layer);
    if (it == film.layers.end()) throw std::runtime_error("render_frame: resume film has no layer \"" + layer + "\"");
    const auto& ch = it->second.channels;
    for (size_t i = 0; i < ch.size(); ++i)
        if (ch[i] == channel) return int(i);
    throw std::runtime_error("render_frame: resume film has no channel " + layer + "." + channel);
}

// Copies whole pixels of every film layer from `src` (any channel order) to
// `dst` (film_layers() order); the channel mapping is looked up once.
class PixelCopier {
public:
    PixelCopier(const Film& src, Film& dst) {
        for (const LayerSpec& s : film_layers()) {
            const Film::Layer& from = src.layers.at(s.name);
            Film::Layer& to = dst.layers.at(s.name);
            const bool same = from.channels == to.channels;
            for (size_t c = 0; c < to.channels.size(); ++c)
                channels_.push_back({from.data.data(), from.channels.size(), size_t(channel_index(src, s.name, to.channels[c])),
                                     to.data.data(), to.channels.size(), c, same});
        }
    }
    // Pixels [p, p + count).
    void copy(size_t p, size_t count = 1) const {
        for (const Channel& c : channels_) {
            if (c.same_layout) {  // whole layer rows at once when both sides agree
                if (c.to_index == 0) std::copy_n(c.from + p * c.from_stride, count * c.from_stride, c.to + p * c.to_stride);
                continue;
            }
            for (size_t q = p; q < p + count; ++q) c.to[q * c.to_stride + c.to_index] = c.from[q * c.from_stride + c.from_index];
        }
    }

private:
    struct Channel {
        const float* from; size_t from_stride, from_index;
        float* to; size_t to_stride, to_index;
        bool same_layout;  // the layer's channels in the same order on both sides
    };
    std::vector<Channel> channels_;
};

// What identifies the frame a film belongs to (checked before resuming).
void identity_metadata(const FrameJob& job, Film& film) {
    for (const auto& [k, v] : job.metadata) film.metadata[k] = v;
    film.metadata["snowfx:spp"] = std::to_string(job.spp);
    film.metadata["snowfx:seed"] = std::to_string(job.seed);
    film.metadata["snowfx:frame"] = std::to_string(job.frame);
    film.metadata["snowfx:filter"] = job.scene->render.filter;
    film.metadata["snowfx:max_depth"] = std::to_string(job.scene->render.max_depth);
    // Independent replicas behind each pixel's variance: its degrees of freedom are replicas - 1.
    film.metadata["snowfx:replicas"] =
        std::to_string(std::clamp(std::min(job.scene->render.replicas, job.spp), 1, kMaxReplicas));
}

// Calls `write` every `seconds` from its own thread until destroyed (also
// when the render throws), so a hard kill loses at most that much work.
// Writing competes with the render for the cores (a zip-compressed 640x360
// checkpoint costs ~0.17 CPU s, bench_farm_checkpoint), so the wait after a
// write is at least 20x that write's duration: checkpoints never take more
// than ~5 % of the time, whatever the period asked and the image size.
class PeriodicCheckpoint {
public:
    PeriodicCheckpoint(double seconds, std::function<void()> write) {
        if (seconds <= 0 || !write) return;
        thread_ = std::thread([this, seconds, write = std::move(write)] {
            std::unique_lock<std::mutex> lock(mutex_);
            std::chrono::duration<double> wait(seconds);
            while (!wake_.wait_for(lock, wait, [this] { return finished_; })) {
                lock.unlock();
                const auto t0 = std::chrono::steady_clock::now();
                write();
                const std::chrono::duration<double> took = std::chrono::steady_clock::now() - t0;
                wait = std::max(std::chrono::duration<double>(seconds), 20 * took);
                lock.lock();
            }
        });
    }
    ~PeriodicCheckpoint() {
        if (!thread_.joinable()) return;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            finished_ = true;
        }
        wake_.notify_one();
        thread_.join();
    }

private:
    std::mutex mutex_;
    std::condition_variable wake_;
    bool finished_ = false;
    std::thread thread_;
};

double process_cpu_seconds() {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Layers {
    std::vector<float>* beauty; std::vector<float>* variance; std::vector<float>* spp;
    std::vector<float>* albedo; std::vector<float>* normal; std::vector<float>* depth; std::vector<float>* id;
};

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
    const size_t n_pixels = size_t(W) * H;

    // Particle snowfall gets its level of detail from a perspective camera
    // (particle_lod.h); orthographic and environment views draw every flake.
    ParticleView view;
    view.eye = glm::vec3(job.camera.position);
    const bool perspective = job.camera.type == "pinhole" || job.camera.type == "thin_lens";
    view.pixel_angle = perspective ? 2 * std::tan(float(job.camera.fov) * 0.5f) / float(H) : 0.0f;
    std::unique_ptr<FrameScene> fs = build_frame_scene(*job.scene, *job.geometry, &view);
    const Camera camera(job.camera, W, H);
    const Filter filter(rs.filter, float(rs.filter_radius));
    // Fewer samples than replicas: one sample each (still independent).
    const uint32_t replicas = uint32_t(std::clamp(std::min(rs.replicas, job.spp), 1, kMaxReplicas));

    Film film = empty_film(W, H);
    Layers L{&film.layers["beauty"].data, &film.layers["variance"].data, &film.layers["spp"].data,
             &film.layers["albedo"].data, &film.layers["normal"].data, &film.layers["depth"].data,
             &film.layers["object_id"].data};
    std::vector<float> nan_per_pixel;
    assign_on_huge_pages(nan_per_pixel, n_pixels, 0.0f);

    // Resume: copy the checkpoint's done pixels; they are never rendered.
    std::vector<uint8_t> resumed(job.resume ? n_pixels : 0, 0);
    size_t resumed_pixels = 0;
    uint64_t resumed_nan = 0, resumed_inf = 0;
    if (job.resume) {
        const Film& r = *job.resume;
        if (r.width != W || r.height != H)
            throw std::runtime_error("render_frame: resume film is " + std::to_string(r.width) + "x" +
                                     std::to_string(r.height) + ", the frame " + std::to_string(W) + "x" +
                                     std::to_string(H));
        for (const LayerSpec& s : film_layers())
            for (const std::string& c : s.channels) channel_index(r, s.name, c);
        const int done_c = channel_index(r, "checkpoint", "done"), nan_c = channel_index(r, "checkpoint", "nan");
        const int count_c = channel_index(r, "spp", "count");
        const Film::Layer& ck = r.layers.at("checkpoint");
        const Film::Layer& counts = r.layers.at("spp");
        for (const auto& [name, l] : r.layers)
            if (l.data.size() != n_pixels * l.channels.size())
                throw std::runtime_error("render_frame: resume film layer \"" + name + "\" has the wrong size");
        const PixelCopier copier(r, film);
        for (size_t p = 0; p < n_pixels; ++p) {
            const size_t nc = ck.channels.size();
            if (ck.data[p * nc + size_t(done_c)] != 1.0f) continue;
            copier.copy(p);
            const float nan = std::max(0.0f, ck.data[p * nc + size_t(nan_c)]);
            const float n = counts.data[p * counts.channels.size() + size_t(count_c)];
            nan_per_pixel[p] = nan;
            resumed[p] = 1;
            ++resumed_pixels;
            resumed_nan += uint64_t(nan);
            resumed_inf += uint64_t(std::max(0.0f, float(job.spp) - n - nan));
        }
    }

    // Setup ends here: "render_seconds" below is the tracing time alone.
    const auto t_built = std::chrono::steady_clock::now();
    const double cpu_built = process_cpu_seconds();
    const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
    const int n_tiles = tiles_x * tiles_y;
    // One flag per (tile column, row) segment: set (release) once its pixels are written.
    std::unique_ptr<std::atomic<uint8_t>[]> segment_done(new std::atomic<uint8_t>[size_t(H) * tiles_x]);
    for (size_t i = 0; i < size_t(H) * tiles_x; ++i) segment_done[i].store(0, std::memory_order_relaxed);
    std::atomic<uint64_t> nan_count{0}, inf_count{0}, rays{0};
    std::atomic<size_t> pixels_done{resumed_pixels};
    std::atomic<bool> cancelled{false};
    std::mutex progress_mutex;

    // The completed pixels only (resumed ones, and segments seen done),
    // with the "checkpoint" layer. Safe to call while workers run.
    auto snapshot = [&]() {
        Film snap = empty_film(W, H);
        const PixelCopier copier(film, snap);
        Film::Layer& ck = snap.layers["checkpoint"];
        ck.channels = {"done", "nan"};
        ck.data.assign(n_pixels * 2, 0.0f);
        size_t done = 0;
        auto take = [&](size_t p, size_t count) {
            copier.copy(p, count);
            for (size_t q = p; q < p + count; ++q) {
                ck.data[2 * q] = 1.0f;
                ck.data[2 * q + 1] = nan_per_pixel[q];
            }
            done += count;
        };
        for (int y = 0; y < H; ++y)
            for (int tx = 0; tx < tiles_x; ++tx) {
                const size_t p0 = size_t(y) * W + size_t(tx) * kTile;
                const size_t count = size_t(std::min(kTile, W - tx * kTile));
                if (segment_done[size_t(y) * tiles_x + tx].load(std::memory_order_acquire)) {
                    take(p0, count);
                } else if (job.resume) {
                    for (size_t p = p0; p < p0 + count; ++p)
                        if (resumed[p]) take(p, 1);
                }
            }
        identity_metadata(job, snap);
        snap.partial = true;
        snap.metadata["snowfx:partial"] = "1";
        snap.metadata["snowfx:done_pixels"] = std::to_string(done);
        return snap;
    };

    // One tile workspace (path tracer included) per thread, reused across its tiles.
    tbb::enumerable_thread_specific<std::unique_ptr<TileWork>> workspaces;

    auto render_tile = [&](int tile) {
        // Denormals are slow and never needed: flush them in every render thread.
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        const int tx = tile % tiles_x;
        const int x0 = tx * kTile, y0 = (tile / tiles_x) * kTile;
        const int x1 = std::min(x0 + kTile, W), y1 = std::min(y0 + kTile, H);
        uint64_t tile_nan = 0, tile_inf = 0, tile_rays = 0;
        std::unique_ptr<TileWork>& local_work = workspaces.local();
        if (!local_work) {
            local_work = std::make_unique<TileWork>(*fs, rs.max_depth);
            local_work->tracer.set_pixel_spread(camera.pixel_spread());
        }
        TileWork& w = *local_work;
        size_t tile_pixels = 0;

        // Sample passes run over the whole tile so that the camera rays of
        // each 4×4 block are traced as one packet; each pixel still sees its
        // samples in order, with the same random numbers.
        w.start(x0, y0, job.seed, replicas,
                [&](int x, int y) { return x < x1 && y < y1 && !(job.resume && resumed[size_t(y) * W + x]); });
        bool stopped = false;
        for (int s = 0; s < job.spp && !stopped; ++s) {
            if (job.cancel && job.cancel->load()) { cancelled = stopped = true; break; }
            // The filter dimensions of all active lanes drawn at once (sampler_batch.h).
            int n_active = 0;
            for (int lane = 0; lane < kLanes; ++lane) {
                w.active[lane] = w.todo[w.lane_slot[lane]];
                if (!w.active[lane]) continue;
                w.samplers[lane]->start_sample(uint32_t(s));
                w.active_samplers[n_active++] = w.samplers[lane];
            }
            draw_2d(n_active, w.active_samplers, w.filter_u);
            for (int lane = 0, j = 0; lane < kLanes; ++lane) {
                if (!w.active[lane]) continue;
                const int slot = w.lane_slot[lane];
                Sampler& sampler = *w.samplers[lane];
                const glm::vec2 off = filter.sample(w.filter_u[j++]);
                // Dimensions a pinhole / a still camera does not read are skipped, not drawn.
                glm::vec2 lens(0.5f);
                if (camera.has_lens()) lens = sampler.get2d();
                else sampler.skip(2);
                // The shutter time: the film pair's third Sobol coordinate, so
                // a pixel's samples are stratified in (x, y, time) together
                // (small moving flakes: their streaks converge faster); its
                // own dimension is kept so later dimensions stay where they were.
                float time = 0;
                if (camera.has_motion()) time = sampler.get_third(0);
                sampler.skip(1);
                w.camera_rays[lane] =
                    camera.generate(glm::vec2(x0 + slot % kTile + 0.5f, y0 + slot / kTile + 0.5f) + off, lens, time);
            }
            w.tracer.trace(kLanes, w.camera_rays, w.active, w.samplers, true, w.results);
            for (int lane = 0; lane < kLanes; ++lane) {
                if (!w.active[lane]) continue;
                tile_rays += w.results[lane].rays;
                tile_inf += w.sums[w.lane_slot[lane]].add(w.results[lane], w.samplers[lane]->replica_of(uint32_t(s)));
            }
        }
        if (stopped) return;  // the tile's pixels are incomplete: none is written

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
            for (std::vector<float>* l : {L.beauty, L.variance, L.albedo, L.normal})
                prefetch(l->data() + 3 * p0, l->data() + 3 * p1);
            for (std::vector<float>* l : {L.depth, L.spp, L.id, &nan_per_pixel})
                prefetch(l->data() + p0, l->data() + p1);
        }
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                const int slot = (y - y0) * kTile + (x - x0);
                if (!w.todo[slot]) continue;
                const PixelSums& ps = w.sums[slot];
                const size_t p = size_t(y) * W + x;
                const int n = ps.n;
                double mean[3], var[3];
                ps.mean_and_variance(int(replicas), mean, var);
                const double inv_hit = ps.n_hit ? 1.0 / ps.n_hit : 0.0;
                for (int c = 0; c < 3; ++c) {
                    (*L.beauty)[3 * p + c] = float(mean[c]);
                    (*L.variance)[3 * p + c] = float(var[c]);
                    (*L.albedo)[3 * p + c] = float(ps.alb[c] * inv_hit);
                }
                glm::vec3 nn(ps.nrm[0], ps.nrm[1], ps.nrm[2]);
                if (glm::dot(nn, nn) > 0) nn = glm::normalize(nn);
                for (int c = 0; c < 3; ++c) (*L.normal)[3 * p + c] = nn[c];
                (*L.depth)[p] = ps.n_hit ? float(ps.depth_sum * inv_hit) : INFINITY;
                (*L.spp)[p] = float(n);
                (*L.id)[p] = float(ps.object_id);
                nan_per_pixel[p] = float(ps.n_nan);
                tile_nan += uint64_t(ps.n_nan);
                ++tile_pixels;
            }
            segment_done[size_t(y) * tiles_x + tx].store(1, std::memory_order_release);
        }
        nan_count += tile_nan;
        inf_count += tile_inf;
        rays += tile_rays;
        const size_t done = pixels_done += tile_pixels;
        if (job.progress) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            job.progress(double(done) / double(n_pixels));
        }
    };

    if (job.progress && resumed_pixels) job.progress(double(resumed_pixels) / double(n_pixels));
    {
        // Only a snapshot with new pixels is passed on. A failing checkpoint
        // never fails the render: the callback reports its own errors.
        size_t last_written = resumed_pixels;
        PeriodicCheckpoint periodic(job.checkpoint ? job.checkpoint_seconds : 0, [&] {
            Film snap = snapshot();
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
                    if (job.cancel && job.cancel->load()) { cancelled = true; return; }
                    render_tile(t);
                }
            });
        });
    }  // the checkpoint thread has stopped here

    // Cancelled: the completed pixels only, resumable (workers have all joined).
    if (cancelled.load()) film = snapshot();
    film.partial = cancelled.load();
    film.nan_samples = resumed_nan + nan_count;
    film.inf_samples = resumed_inf + inf_count;
    film.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    identity_metadata(job, film);
    film.metadata["snowfx:partial"] = film.partial ? "1" : "0";
    film.metadata["snowfx:nan_samples"] = std::to_string(film.nan_samples);
    film.metadata["snowfx:inf_samples"] = std::to_string(film.inf_samples);
    film.metadata["snowfx:rays"] = std::to_string(rays.load());  // traced by this call (not the resumed pixels)
    film.metadata["snowfx:resumed_pixels"] = std::to_string(resumed_pixels);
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
