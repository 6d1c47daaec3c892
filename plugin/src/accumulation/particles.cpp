#include "accumulation/particles.h"

#include "accumulation/random.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace snowfx::plugin::accumulation {
namespace {
constexpr double kGravity = 9.81;
constexpr size_t kGrain = 4096;
constexpr int kTile = 16;  // nodes per side of a ceiling tile

// Highest surface over each kTile x kTile block of cells (its border nodes
// included, so it bounds the bilinear surface inside the block). A step whose
// segment stays above the ceilings it crosses cannot hit anything, and skips
// the per-substep surface lookups (most of the sky is far above the ground).
struct Ceiling {
    int tx = 0, tz = 0;
    std::vector<float> max;
    float min_top = 0;
    Ceiling(const Heightfield& f, const std::vector<float>& top)
        : tx((f.nx() - 2) / kTile + 1), tz((f.nz() - 2) / kTile + 1) {
        max.assign(size_t(tx) * size_t(tz), -std::numeric_limits<float>::infinity());
        std::vector<float> row_min(size_t(tz), std::numeric_limits<float>::infinity());
        tbb::parallel_for(tbb::blocked_range<int>(0, tz), [&](const tbb::blocked_range<int>& r) {
            for (int b = r.begin(); b != r.end(); ++b) {
                const int j1 = std::min(f.nz() - 1, (b + 1) * kTile);
                for (int j = b * kTile; j <= j1; ++j)
                    for (int i = 0; i < f.nx(); ++i) {
                        const float h = top[f.index(i, j)];
                        row_min[size_t(b)] = std::min(row_min[size_t(b)], h);
                        const int a0 = std::min(i / kTile, tx - 1);
                        float& m0 = max[size_t(b) * size_t(tx) + size_t(a0)];
                        m0 = std::max(m0, h);
                        if (i % kTile == 0 && i > 0) {  // a border node also bounds the block to its left
                            float& m1 = max[size_t(b) * size_t(tx) + size_t(a0 - 1)];
                            m1 = std::max(m1, h);
                        }
                    }
            }
        });
        // Rows shared by two blocks were scanned by both: nothing else to merge.
        min_top = *std::min_element(row_min.begin(), row_min.end());
    }
    // Highest surface under the x-z bounding box of a segment (clamped to the grid).
    float over(const Heightfield& f, glm::vec3 a, glm::vec3 b) const {
        auto tile = [&](float x, float z, int& i, int& j) {
            i = std::clamp(int((x - float(f.x0())) / float(f.dx())) / kTile, 0, tx - 1);
            j = std::clamp(int((z - float(f.z0())) / float(f.dx())) / kTile, 0, tz - 1);
        };
        int ia, ja, ib, jb;
        tile(std::min(a.x, b.x), std::min(a.z, b.z), ia, ja);
        tile(std::max(a.x, b.x), std::max(a.z, b.z), ib, jb);
        float m = -std::numeric_limits<float>::infinity();
        for (int j = ja; j <= jb; ++j)
            for (int i = ia; i <= ib; ++i) m = std::max(m, max[size_t(j) * size_t(tx) + size_t(i)]);
        return m;
    }
};

StepCounters operator+(StepCounters a, const StepCounters& b) {
    a.births += b.births; a.deposits += b.deposits; a.expired += b.expired; a.lost += b.lost;
    a.deposited_quanta += b.deposited_quanta; a.lost_quanta += b.lost_quanta;
    return a;
}
}  // namespace

ParticleSystem::ParticleSystem(const ParticleSettings& settings, uint64_t seed)
    : settings_(settings), seed_(seed), pool_(size_t(std::max<int64_t>(settings.pool, 0))) {}

void ParticleSystem::spawn(size_t i, uint64_t step, const WindField& wind) {
    const ParticleSettings& s = settings_;
    StreamRng rng(seed_ ^ 0x5350415750ull, i, step);
    const glm::vec2 w = wind.mean();
    glm::dvec3 p = s.emitter.sample(rng);
    double fallen = 0;  // s
    if (step == 0 && p.y > s.prewarm_y0) {  // as if falling since before t = 0
        const double y = s.prewarm_y0 + (p.y - s.prewarm_y0) * rng.uniform();
        fallen = (p.y - y) / s.terminal_speed;
        p = glm::dvec3(p.x + w.x * fallen, y, p.z + w.y * fallen);
    }
    pool_.pos[i] = glm::vec3(p);
    pool_.vel[i] = glm::vec3(w.x, -float(s.terminal_speed), w.y);
    pool_.age[i] = float(fallen);
    pool_.life[i] = float(s.lifespan * (0.5 + 0.5 * rng.uniform()));
    pool_.alive[i] = 1;
}

StepCounters ParticleSystem::step(uint64_t step, double dt, const WindField& wind, Heightfield& field,
                                  int64_t* queue, const std::vector<float>* surface) {
    const ParticleSettings& s = settings_;
    const float t = float(double(step) * dt);
    const float tau = float(s.terminal_speed / kGravity);
    const float decay = std::exp(-float(dt) / tau);
    const float jitter = float(s.flurry) * std::sqrt(std::max(0.0f, 1.0f - decay * decay));
    const float max_sub_len = float(0.5 * field.dx());
    const float eps = float(s.epsilon);
    const float* top = surface ? surface->data() : field.top().data();
    const Ceiling ceiling(field, surface ? *surface : field.top());
    // The air of this step on a lattice over the grid and the emitter.
    const glm::dvec3 elo = s.emitter.lo(), ehi = s.emitter.hi();
    const WindLattice air(wind, t,
                          glm::vec3(float(std::min(elo.x, field.x0())), ceiling.min_top,
                                    float(std::min(elo.z, field.z0()))),
                          glm::vec3(float(std::max(ehi.x, field.x1())), float(std::max(ehi.y, double(ceiling.min_top))),
                                    float(std::max(ehi.z, field.z1()))));
    const float floor_y = ceiling.min_top;
    const uint64_t n = pool_.size();
    const double birth_steps_per_particle = n ? s.birth_ramp / dt / double(n) : 0.0;

    auto move = [&](size_t i, StepCounters& c) {
        pool_.hit[i] = 0;
        if (!pool_.alive[i]) {
            if (double(step) >= std::floor(double(i) * birth_steps_per_particle)) {
                spawn(i, step, wind);
                ++c.births;
            }
            return;
        }
        pool_.age[i] += float(dt);
        if (pool_.age[i] > pool_.life[i]) {
            pool_.alive[i] = 0;
            ++c.expired;
            return;
        }
        StreamRng rng(seed_, i, step);
        const glm::vec3 p = pool_.pos[i], v = pool_.vel[i];
        const glm::vec3 target = air.at(p) - glm::vec3(0.0f, float(s.terminal_speed), 0.0f);
        glm::vec3 v1 = target + (v - target) * decay;
        v1.x += jitter * rng.normal();
        v1.z += jitter * rng.normal();
        const glm::vec3 disp = 0.5f * (v + v1) * float(dt);
        const glm::vec3 end = p + disp;
        if (std::min(p.y, end.y) - eps > ceiling.over(field, p, end)) {  // clear of the surface
            pool_.pos[i] = end;
            pool_.vel[i] = v1;
            return;
        }
        const int subs = std::clamp(int(std::ceil(glm::length(disp) / max_sub_len)), 1, s.max_substeps);
        const float inf = std::numeric_limits<float>::infinity();
        glm::vec3 p0 = p;
        float f0 = field.contains(p0.x, p0.z) ? p0.y - field.surface_at(p0.x, p0.z, top) - eps : inf;
        for (int k = 1; k <= subs; ++k) {
            const glm::vec3 p1 = p + disp * (float(k) / float(subs));
            if (!field.contains(p1.x, p1.z)) {
                // Outside the grid and below the border's surface (clamped
                // lookup): it would have landed on ground beyond the grid,
                // so it must not blow in at the border and pile up there.
                if (p1.y < floor_y || p1.y < field.surface_at(p1.x, p1.z, top)) {
                    pool_.alive[i] = 0;
                    ++c.lost;
                    c.lost_quanta += carried(i, dt);
                    return;
                }
                p0 = p1; f0 = inf;
                continue;
            }
            const float f1 = p1.y - field.surface_at(p1.x, p1.z, top) - eps;
            if (f1 <= 0.0f) {
                if (f0 == inf) {  // came in from outside the grid below the surface: see above
                    pool_.alive[i] = 0;
                    ++c.lost;
                    c.lost_quanta += carried(i, dt);
                    return;
                }
                // Where the segment crosses the surface (linear in the height gap).
                const float u = f0 <= 0.0f ? 1.0f : f0 / (f0 - f1);
                const glm::vec3 h = p0 + (p1 - p0) * u;
                pool_.pos[i] = h;
                pool_.hit_xz[i] = glm::vec2(h.x, h.z);
                pool_.hit[i] = 1;
                pool_.alive[i] = 0;
                ++c.deposits;
                c.deposited_quanta += carried(i, dt);
                return;
            }
            p0 = p1; f0 = f1;
        }
        pool_.pos[i] = p + disp;
        pool_.vel[i] = v1;
    };

    const StepCounters counters = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, n, kGrain), StepCounters{},
        [&](const tbb::blocked_range<size_t>& r, StepCounters c) {
            for (size_t i = r.begin(); i != r.end(); ++i) move(i, c);
            return c;
        },
        [](const StepCounters& a, const StepCounters& b) { return a + b; });

    if (counters.deposits > 0) {
        // Deposits after every particle has moved: integer atomic adds commute.
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kGrain), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i)
                if (pool_.hit[i]) {
                    const glm::vec2 h = pool_.hit_xz[i];
                    field.splat(h.x, h.y, carried(i, dt), queue ? queue : field.snow().data());
                    field.add_hit(h.x, h.y);
                }
        });
        if (!queue) tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kGrain), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i != r.end(); ++i)
                if (pool_.hit[i]) field.refresh_top_around(pool_.hit_xz[i].x, pool_.hit_xz[i].y);
        });
    }
    return counters;
}

}  // namespace snowfx::plugin::accumulation
