// Cohesion: what a layer of snow makes of the relief under it (docs/cover.md).
//
// 1. The top is smooth at the depth scale. Fresh snow is cohesive: it bridges
//    pits and buries bumps smaller than its own depth, so a 4 cm snowfall on
//    a scanned statue is a smooth cap, not an offset of every scale of the
//    scan. The thickness t is chosen to minimise
//        sum_v a_v (t_v - t0_v)^2  +  lambda * sum_e w_e (Phi_v - Phi_w)^2,
//    Phi_v - Phi_w = (q_v - q_w) . n_e the step of the snow's top q = p + n t
//    across edge e measured along the edge's mean normal n_e: the host's
//    relief enters through (p_v - p_w) . n_e, the curvature of a smooth host
//    does not (for a sphere it is zero), so caps are not shrunk. With
//    w_e = A_e / |e|^2 the second sum is about (lambda / 2) * integral
//    |grad Phi|^2 (A_e: the area shared by the edge), a screened Poisson
//    smoothing of length L = sqrt(lambda / 2) = cohesion * depth. The host
//    enters only where it bends between neighbouring samples (scan noise,
//    creases finer than the spacing): relief the mesh resolves is kept in
//    the top (docs/cover.md).
//    Both ends of an edge see it at the same angle, so the smoothing moves
//    mass and creates none; the small rest (the solver's tolerance, layers
//    clamped at zero) is given back by one scale factor per surface. It acts
//    where snow can rest (faces up to 87 deg, open sky, not masked); no snow
//    crosses the edge of that domain.
// 2. Thin layers gather into patches. A layer a few transport mean free paths
//    thick (about 3 mm each in fresh snow) lets the host show through: a
//    uniform 2 mm film renders as grey, while real light snow on a steep
//    face lies in patches, in hollows and on small ledges, with bare stone
//    between. Where the smoothed layer is thinner than patch_thickness (tp),
//    a fraction t / tp of the area is covered tp deep and the rest left bare:
//    a coherent score, all at the depth scale (how much more the host faces
//    up over a patch about the depth across than over the face a few depths
//    across, plus fBm of the depth's wavelength), mapped to about uniform on
//    [0, 1], picks the covered part, with soft edges; one scale factor per
//    surface keeps the mass exact. Relief finer than the depth (one scan
//    facet facing up) does not enter it: the patches' outlines are smooth
//    at the depth scale, not ragged at the scan's.
// 3. No flecks on steep faces. A piece of the visible snow smaller than the
//    depth across is not a patch: one made of the film's patches goes to
//    the other patches; any other on host that is steeper than the repose
//    angle at the depth scale (no ledge of that size holds it) goes to the
//    rest of the surface's snow. Both conserve the mass.
#include "core/disjoint_sets.h"
#include "core/rng.h"
#include "cover/coverage.h"
#include "cover/surface_graph.h"
#include "snowfx/common/perlin.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace snowfx::plugin::cover {
namespace {

constexpr double kContact = 0.05;  // as in settle.cpp: steeper than 87 deg carries no snow
constexpr size_t kBlock = 4096;

// Deterministic parallel sum: fixed blocks, added in order.
template <class F>
double block_sum(size_t n, F f) {
    const size_t nb = (n + kBlock - 1) / kBlock;
    std::vector<double> part(nb, 0.0);
    tbb::parallel_for(size_t(0), nb, [&](size_t b) {
        double s = 0;
        for (size_t i = b * kBlock, e = std::min(n, (b + 1) * kBlock); i < e; ++i) s += f(i);
        part[b] = s;
    });
    return std::accumulate(part.begin(), part.end(), 0.0);
}

template <class F>
void parallel_rows(size_t n, F f) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kBlock), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) f(i);
    });
}

// Restores the mass of `t` to `target` by scaling the entries `scaled` marks.
void restore_mass(const CoveredSurface& c, std::vector<double>& t, const std::vector<uint8_t>& scaled, double target) {
    const double now = block_sum(t.size(), [&](size_t v) { return scaled[v] ? t[v] * c.area[v] : 0.0; });
    const double fixed = block_sum(t.size(), [&](size_t v) { return scaled[v] ? 0.0 : t[v] * c.area[v]; });
    if (!(now > 0)) return;
    const double k = (target - fixed) / now;
    if (!(k > 0) || !std::isfinite(k)) return;
    parallel_rows(t.size(), [&](size_t v) { if (scaled[v]) t[v] *= k; });
}

// The rows a solve works on (ascending), and where each fixed block of
// kBlock row numbers starts among them: a sum over them uses the blocks of
// block_sum, each added in row order, so it is bit for bit the sum over all
// rows when the others add exact zeros.
struct Rows {
    std::vector<uint32_t> id;
    std::vector<uint32_t> block_start;  // per block of kBlock row numbers (and one past the last)
};

Rows rows_of(const std::vector<uint8_t>& in) {
    const size_t n = in.size(), nb = (n + kBlock - 1) / kBlock;
    Rows r;
    r.block_start.assign(nb + 1, 0);
    tbb::parallel_for(size_t(0), nb, [&](size_t b) {
        uint32_t m = 0;
        for (size_t v = b * kBlock, e = std::min(n, (b + 1) * kBlock); v < e; ++v) m += in[v] != 0;
        r.block_start[b + 1] = m;
    });
    for (size_t b = 0; b < nb; ++b) r.block_start[b + 1] += r.block_start[b];
    r.id.resize(r.block_start[nb]);
    tbb::parallel_for(size_t(0), nb, [&](size_t b) {
        uint32_t k = r.block_start[b];
        for (size_t v = b * kBlock, e = std::min(n, (b + 1) * kBlock); v < e; ++v)
            if (in[v]) r.id[k++] = uint32_t(v);
    });
    return r;
}

// A sum of products over the marked rows in their local numbering (0..m-1
// in row order), in the fixed blocks of block_sum: block b holds the local
// rows block_start[b] to block_start[b + 1], added in order. f gives each
// row's two factors; each is added as one fused multiply-add, written out
// so the rounding does not hang on whether the compiler contracts a product
// returned by f into the sum (with the compact rows it stopped doing so for
// one of the three sums, and the dragon's top moved by 2e-16 m).
template <class F>
double rows_sum(const Rows& rows, F f) {
    const size_t nb = rows.block_start.size() - 1;
    std::vector<double> part(nb, 0.0);
    tbb::parallel_for(size_t(0), nb, [&](size_t b) {
        double s = 0;
        for (uint32_t i = rows.block_start[b]; i < rows.block_start[b + 1]; ++i) {
            const auto [u, w] = f(i);
            s = std::fma(u, w, s);
        }
        part[b] = s;
    });
    return std::accumulate(part.begin(), part.end(), 0.0);
}

// Solves (D - C) x = rhs by conjugate gradients, Jacobi preconditioned, from
// the given x: D = diag, C the per-edge couplings of the rows `in` marks,
// which couple only to rows `in` marks (the others are diagonal, solved
// directly: with x = rhs / diag there, as the callers start, their residual
// is zero and conjugate gradients would leave them). The iterations run on a
// compact copy of the marked rows (on the dragon's top 40 % of the rows, its
// patches' 28 %): numbered 0..m-1 in row order, with only their non-zero
// couplings, so each pass streams through short dense arrays instead of
// picking rows out of the whole surface's. Three passes per iteration
// (products fused into the sums, which use fixed blocks: the same result on
// any thread count, and the same as iterating over every row, since the rows
// and couplings left out add exact zeros). The stopping test is relative to
// the whole right-hand side.
void solve_spd(const SurfaceGraph& g, const std::vector<uint8_t>& in, const std::vector<double>& diag,
               const std::vector<float>& coupling, const std::vector<double>& rhs, std::vector<double>& x) {
    const size_t n = x.size();
    const Rows rows = rows_of(in);
    const size_t m = rows.id.size();
    parallel_rows(n, [&](size_t v) { if (!in[v]) x[v] = rhs[v] / diag[v]; });
    const double b2 = block_sum(n, [&](size_t v) { return rhs[v] * rhs[v] / diag[v]; });
    // The compact system: local diagonal, couplings (CSR in local numbers), right-hand side, start.
    std::vector<uint32_t> local(n);  // read only at marked rows
    parallel_rows(m, [&](size_t i) { local[rows.id[i]] = uint32_t(i); });
    std::vector<uint32_t> start(m + 1, 0);
    parallel_rows(m, [&](size_t i) {
        uint32_t c = 0;
        for (uint32_t k = g.nb_start[rows.id[i]]; k < g.nb_start[rows.id[i] + 1]; ++k) c += coupling[k] != 0.0f;
        start[i + 1] = c;
    });
    for (size_t i = 0; i < m; ++i) start[i + 1] += start[i];
    std::vector<uint32_t> col(start[m]);
    std::vector<float> w(start[m]);
    std::vector<double> d(m), b(m), xl(m), r(m), z(m), p(m), q(m);
    parallel_rows(m, [&](size_t i) {
        const uint32_t v = rows.id[i];
        uint32_t j = start[i];
        for (uint32_t k = g.nb_start[v]; k < g.nb_start[v + 1]; ++k)
            if (coupling[k] != 0.0f) col[j] = local[g.nb[k]], w[j] = coupling[k], ++j;
        d[i] = diag[v], b[i] = rhs[v], xl[i] = x[v];
    });
    auto apply_row = [&](const std::vector<double>& y, size_t i) {
        double s = d[i] * y[i];
        for (uint32_t k = start[i]; k < start[i + 1]; ++k) s -= w[k] * y[col[k]];
        return s;
    };
    parallel_rows(m, [&](size_t i) { r[i] = b[i] - apply_row(xl, i), z[i] = r[i] / d[i], p[i] = z[i]; });
    double rz = rows_sum(rows, [&](size_t i) { return std::pair(r[i], z[i]); });
    for (int it = 0; it < 1000 && rz > 1e-16 * b2; ++it) {
        const double pq = rows_sum(rows, [&](size_t i) { return std::pair(p[i], q[i] = apply_row(p, i)); });
        if (!(pq > 0)) break;
        const double alpha = rz / pq;
        const double rz2 = rows_sum(rows, [&](size_t i) {
            xl[i] += alpha * p[i], r[i] -= alpha * q[i], z[i] = r[i] / d[i];
            return std::pair(r[i], z[i]);
        });
        const double beta = rz2 / rz;
        rz = rz2;
        parallel_rows(m, [&](size_t i) { p[i] = z[i] + beta * p[i]; });
    }
    parallel_rows(m, [&](size_t i) { x[rows.id[i]] = xl[i]; });
}

void smooth_top(CoveredSurface& c, const SurfaceGraph& g, double length) {
    const size_t n = c.positions.size();
    // Where snow can rest and take part.
    std::vector<uint8_t> in(n);
    parallel_rows(n, [&](size_t v) {
        in[v] = c.support[v].y > kContact && c.exposure[v] > 0 && c.mask[v] > 0 && c.area[v] > 0;
    });
    const double lambda = 2 * length * length;
    // Per edge entry: weight (lambda w_e c_e^2) and the host step term (lambda w_e c_e g_e), from v's side.
    std::vector<float> coupling(g.nb.size(), 0.0f);
    std::vector<double> diag(n, 0.0), rhs(n, 0.0);
    parallel_rows(n, [&](size_t v) {
        if (!in[v]) {
            diag[v] = 1, rhs[v] = c.thickness[v];
            return;
        }
        const uint32_t deg_v = g.nb_start[v + 1] - g.nb_start[v];
        double d = c.area[v], r = c.area[v] * c.thickness[v];
        for (uint32_t k = g.nb_start[v]; k < g.nb_start[v + 1]; ++k) {
            const uint32_t w = g.nb[k];
            if (!in[w]) continue;  // no snow moves across the edge of the domain
            const glm::dvec3 nv = c.normals[v], nw = c.normals[w];
            glm::dvec3 ne = nv + nw;
            const double len = glm::length(ne);
            if (!(len > 1e-6)) continue;
            ne /= len;
            const glm::dvec3 e = glm::dvec3(c.positions[v]) - glm::dvec3(c.positions[w]);
            // An edge shorter than a tenth of the length binds its ends as one a
            // tenth long would (still 200 times their area): scan slivers then
            // do not make the system stiff (the dragon's never converged).
            const double e2 = std::max(glm::dot(e, e), 0.01 * length * length);
            const uint32_t deg_w = g.nb_start[w + 1] - g.nb_start[w];
            const double area_e = c.area[v] / deg_v + c.area[w] / std::max(deg_w, 1u);
            // ce from both ends, summed in an order-free way: the matrix is then
            // exactly symmetric (conjugate gradients stall on a slightly
            // asymmetric one: the dragon's never converged in 1000 iterations).
            const double we = lambda * area_e / e2, ce = 0.5 * (glm::dot(nv, ne) + glm::dot(nw, ne)), ge = glm::dot(e, ne);
            d += we * ce * ce;
            r -= we * ce * ge;
            coupling[k] = float(we * ce * ce);
        }
        diag[v] = d, rhs[v] = r;
    });
    std::vector<double> x = c.thickness;
    solve_spd(g, in, diag, coupling, rhs, x);
    const double before = block_sum(n, [&](size_t v) { return in[v] ? c.thickness[v] * c.area[v] : 0.0; });
    parallel_rows(n, [&](size_t v) { if (in[v]) c.thickness[v] = std::max(0.0, x[v]); });
    // Outside the domain nothing changed; inside, the mass it had.
    const double outside = block_sum(n, [&](size_t v) { return in[v] ? 0.0 : c.thickness[v] * c.area[v]; });
    restore_mass(c, c.thickness, in, before + outside);
}

// The field u0 smoothed over `length` on the vertices `in` marks (screened
// Poisson, the weights of smooth_top without the host's step): what u0 is at
// that scale. Edges between vertices whose supports differ by more than 60
// degrees do not couple (a fin's two sides, as in shed_flecks).
std::vector<double> smooth_field(const CoveredSurface& c, const SurfaceGraph& g, const std::vector<uint8_t>& in,
                                 const std::vector<double>& u0, double length) {
    const size_t n = u0.size();
    const double lambda = 2 * length * length;
    std::vector<float> coupling(g.nb.size(), 0.0f);
    std::vector<double> diag(n, 1.0), rhs(u0);
    parallel_rows(n, [&](size_t v) {
        if (!in[v]) return;
        const uint32_t deg_v = g.nb_start[v + 1] - g.nb_start[v];
        double d = c.area[v];
        for (uint32_t k = g.nb_start[v]; k < g.nb_start[v + 1]; ++k) {
            const uint32_t w = g.nb[k];
            if (!in[w] || glm::dot(c.support[v], c.support[w]) < 0.5f) continue;
            const glm::dvec3 e = glm::dvec3(c.positions[v]) - glm::dvec3(c.positions[w]);
            const double e2 = std::max(glm::dot(e, e), 0.01 * length * length);  // (as in smooth_top)
            const uint32_t deg_w = g.nb_start[w + 1] - g.nb_start[w];
            const double we = lambda * (c.area[v] / deg_v + c.area[w] / std::max(deg_w, 1u)) / e2;
            d += we;
            coupling[k] = float(we);
        }
        diag[v] = d, rhs[v] = c.area[v] * u0[v];
    });
    std::vector<double> u = u0;
    solve_spd(g, in, diag, coupling, rhs, u);
    return u;
}

// The pieces of the visible snow: sets of the triangles whose three vertices
// are thicker than `visible` (the ones the mesh keeps), joined where they
// touch, at an edge or at a corner (the mesh splits a shared corner, but two
// triangles meeting there are not isolated from each other).
struct Pieces {
    static constexpr uint32_t kNone = UINT32_MAX;
    std::vector<uint32_t> of_face;  // per triangle: its piece (the lowest triangle id in it), kNone if not shown
    std::vector<double> area;       // per piece id (indexed like of_face): m^2
};

Pieces find_pieces(const CoveredSurface& c, const std::vector<double>& t, double visible) {
    const size_t nf = c.indices.size() / 3;
    auto shown = [&](size_t f) {
        return t[c.indices[3 * f]] > visible && t[c.indices[3 * f + 1]] > visible && t[c.indices[3 * f + 2]] > visible;
    };
    core::DisjointSets sets(nf);
    std::vector<uint32_t> first(c.positions.size(), Pieces::kNone);  // per vertex: a shown triangle on it
    for (size_t f = 0; f < nf; ++f) {
        if (!shown(f)) continue;
        for (int k = 0; k < 3; ++k) {
            uint32_t& h = first[c.indices[3 * f + k]];
            if (h == Pieces::kNone) h = uint32_t(f);
            else sets.unite(uint32_t(f), h);
        }
    }
    // A piece is named by its lowest triangle id, whatever the union order.
    std::vector<uint32_t> lowest(nf, Pieces::kNone);
    for (size_t f = 0; f < nf; ++f)
        if (shown(f)) {
            uint32_t& l = lowest[sets.find(uint32_t(f))];
            if (l == Pieces::kNone) l = uint32_t(f);
        }
    Pieces p;
    p.of_face.assign(nf, Pieces::kNone);
    p.area.assign(nf, 0.0);
    for (size_t f = 0; f < nf; ++f) {
        if (!shown(f)) continue;
        const uint32_t* i = &c.indices[3 * f];
        const glm::dvec3 p0 = c.positions[i[0]], p1 = c.positions[i[1]], p2 = c.positions[i[2]];
        p.of_face[f] = lowest[sets.find(uint32_t(f))];
        p.area[p.of_face[f]] += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
    }
    return p;
}

// A piece's area against a bound: below it by more than rounding (a piece
// of exactly the bound's area, common on a regular grid, must not go one way
// in a scene and the other in the same scene scaled).
bool smaller(double area, double bound) { return area < bound * (1 - 1e-6); }

// Marks in `drop` the vertices of the pieces `gone` marks (per piece id).
void mark_dropped(const CoveredSurface& c, const Pieces& p, const std::vector<uint8_t>& gone, std::vector<uint8_t>& drop) {
    for (size_t f = 0; f < p.of_face.size(); ++f)
        if (p.of_face[f] != Pieces::kNone && gone[p.of_face[f]])
            for (int k = 0; k < 3; ++k) drop[c.indices[3 * f + k]] = 1;
}

// Marks in `drop` the vertices of the pieces smaller than `min_area` made of
// thin vertices only (a piece that reaches thicker snow is part of it);
// returns whether any was found.
bool find_small_pieces(const CoveredSurface& c, const std::vector<uint8_t>& thin,
                       const std::vector<double>& t, double visible, double min_area, std::vector<uint8_t>& drop) {
    const Pieces p = find_pieces(c, t, visible);
    std::vector<uint8_t> all_thin(p.of_face.size(), 1), gone(p.of_face.size(), 0);
    for (size_t f = 0; f < p.of_face.size(); ++f)
        if (p.of_face[f] != Pieces::kNone)
            for (int k = 0; k < 3; ++k)
                if (!thin[c.indices[3 * f + k]]) all_thin[p.of_face[f]] = 0;
    bool any = false;
    for (size_t r = 0; r < gone.size(); ++r)
        if (p.area[r] > 0 && smaller(p.area[r], min_area) && all_thin[r]) gone[r] = 1, any = true;
    if (any) mark_dropped(c, p, gone, drop);
    return any;
}

// `tp`: the patch thickness; `depth`: the scale of the patches (the snow's
// depth, or three spacings where the mesh cannot resolve that); a piece
// smaller than `min_area` is not a patch; `visible`: the thinnest layer the
// mesh shows.
void gather_patches(CoveredSurface& c, const SurfaceGraph& g, double tp, double depth, double min_area, double visible,
                    uint64_t seed) {
    const size_t n = c.positions.size();
    std::vector<uint8_t> thin(n);
    parallel_rows(n, [&](size_t v) { thin[v] = c.thickness[v] > 0 && c.thickness[v] < tp && c.area[v] > 0; });
    std::vector<uint32_t> ids;
    for (uint32_t v = 0; v < n; ++v)
        if (thin[v]) ids.push_back(v);
    if (ids.empty()) return;
    // Score, all at the depth scale: how much more the host, seen over a patch
    // about the depth across, faces up than the face round it a few depths
    // across (snow lodges on ledges and in hollows of the layer's own size;
    // one scan facet facing up on a flank is not one), plus a coherent noise
    // of the depth's wavelength; mapped to about uniform on [0, 1] below.
    std::vector<double> up(n);
    parallel_rows(n, [&](size_t v) { up[v] = c.support[v].y; });
    const std::vector<double> near = smooth_field(c, g, thin, up, 0.5 * depth);
    const std::vector<double> far = smooth_field(c, g, thin, up, 2.0 * depth);
    const common::Perlin<float> noise(common::mix64(seed ^ 0x7061746368ull));
    std::vector<float> score(ids.size());
    parallel_rows(ids.size(), [&](size_t i) {
        const uint32_t v = ids[i];
        const glm::vec3 q = c.positions[v] / float(depth);
        score[i] = float(0.5 * noise.fbm(q.x, q.y, q.z, 2) + 4.0 * (near[v] - far[v]));
    });
    // To about uniform on [0, 1] through the normal distribution of the same
    // spread (a continuous map: a tiny change of the input is a tiny change of
    // the patches; a rank would jump).
    const double var = block_sum(ids.size(), [&](size_t i) { return double(score[i]) * score[i]; }) / double(ids.size());
    const double sigma = std::sqrt(std::max(var, 1e-12));
    std::vector<float> rank(ids.size());
    parallel_rows(ids.size(), [&](size_t i) { rank[i] = float(0.5 * std::erfc(-score[i] / (sigma * std::sqrt(2.0)))); });
    // Covered where the score beats 1 - t/tp; a soft edge a tenth of it wide.
    const double before = block_sum(ids.size(), [&](size_t i) { return c.thickness[ids[i]] * c.area[ids[i]]; });
    std::vector<double> t = c.thickness;
    parallel_rows(ids.size(), [&](size_t i) {
        const uint32_t v = ids[i];
        const double f = c.thickness[v] / tp, x = std::clamp((rank[i] - (1 - f)) / 0.1 + 0.5, 0.0, 1.0);
        t[v] = tp * x * x * (3 - 2 * x);
    });
    // A piece smaller than the depth across is not a patch: its mass goes to
    // the others (the scale factor below). Scaling can lift a patch's fringe
    // over `visible`, so the pieces are looked for again after it.
    auto scale_to = [&](std::vector<double>& u) {
        const double after = block_sum(ids.size(), [&](size_t i) { return u[ids[i]] * c.area[ids[i]]; });
        if (!(after > 0)) return false;
        const double k = before / after;
        for (uint32_t v : ids) u[v] *= k;
        return true;
    };
    std::vector<uint8_t> drop(n, 0);
    for (int pass = 0; pass < 4; ++pass) {
        std::vector<double> u = t;
        if (!scale_to(u)) return;  // too little to make one patch: the film stays
        std::fill(drop.begin(), drop.end(), 0);
        if (!find_small_pieces(c, thin, u, visible, min_area, drop)) break;
        std::vector<double> kept = t;
        for (uint32_t v : ids)
            if (drop[v]) kept[v] = 0;
        if (!scale_to(kept)) break;  // every piece small: keep them rather than the film
        t = std::move(kept);
    }
    if (!scale_to(t)) return;
    for (uint32_t v : ids) c.thickness[v] = t[v];
}

// A visible piece smaller than the depth across (area < depth^2) that no
// ledge of the depth's scale holds: where the host within `reach` of its
// middle, seen as the layer sees it (the area-weighted support of the
// vertices there facing within 60 degrees of the piece's), is steeper than
// the repose angle. Such a fleck (settled snow on one scan facet facing up,
// a patch's cut-off fringe) is not something snow makes on a steep face: its
// mass goes to the rest of the surface's snow, in proportion (mass exact).
void shed_flecks(CoveredSurface& c, const SurfaceGraph& g, double depth, double reach, double cos_repose, double visible) {
    const size_t n = c.positions.size(), nf = c.indices.size() / 3;
    const Pieces p = find_pieces(c, c.thickness, visible);
    // Each small piece's vertices and its area-weighted middle.
    std::vector<std::vector<uint32_t>> verts(nf);
    std::vector<glm::dvec3> mid(nf, glm::dvec3(0));
    for (size_t f = 0; f < nf; ++f) {
        const uint32_t r = p.of_face[f];
        if (r == Pieces::kNone || !smaller(p.area[r], depth * depth)) continue;
        const uint32_t* i = &c.indices[3 * f];
        const glm::dvec3 p0 = c.positions[i[0]], p1 = c.positions[i[1]], p2 = c.positions[i[2]];
        mid[r] += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0)) * (p0 + p1 + p2) / 3.0;
        verts[r].insert(verts[r].end(), i, i + 3);
    }
    std::vector<uint8_t> gone(nf, 0);
    std::vector<uint32_t> seen(n, Pieces::kNone);
    bool any = false;
    for (uint32_t r = 0; r < nf; ++r) {
        if (verts[r].empty()) continue;
        const glm::dvec3 centre = mid[r] / p.area[r];
        glm::dvec3 own(0);
        for (uint32_t v : verts[r]) own += c.area[v] * glm::dvec3(c.support[v]);
        if (!(glm::length(own) > 0)) continue;
        own = glm::normalize(own);
        // The host round it, over the surface (not through the air: a fin's far side is not its host).
        glm::dvec3 sum(0);
        std::vector<uint32_t> queue;
        for (uint32_t v : verts[r])
            if (seen[v] != r) seen[v] = r, queue.push_back(v);
        for (size_t q = 0; q < queue.size(); ++q) {
            const uint32_t v = queue[q];
            sum += c.area[v] * glm::dvec3(c.support[v]);
            for (uint32_t k = g.nb_start[v]; k < g.nb_start[v + 1]; ++k) {
                const uint32_t w = g.nb[k];
                if (seen[w] == r || glm::length(glm::dvec3(c.positions[w]) - centre) > reach ||
                    glm::dot(glm::dvec3(c.support[w]), own) < 0.5)
                    continue;
                seen[w] = r, queue.push_back(w);
            }
        }
        const double len = glm::length(sum);
        if (len > 0 && sum.y / len < cos_repose) gone[r] = 1, any = true;
    }
    if (!any) return;
    std::vector<uint8_t> drop(n, 0);
    mark_dropped(c, p, gone, drop);
    const double before = block_sum(n, [&](size_t v) { return c.thickness[v] * c.area[v]; });
    std::vector<uint8_t> rest(n);
    for (size_t v = 0; v < n; ++v) {
        if (drop[v]) c.thickness[v] = 0;
        rest[v] = c.thickness[v] > 0;
    }
    restore_mass(c, c.thickness, rest, before);
}

}  // namespace

void apply_cohesion(std::vector<CoveredSurface>& surfaces, const CoverSettings& s, double spacing) {
    const double length = s.cohesion * s.depth;
    const double tp = std::min(s.patch_thickness, 0.5 * s.depth);
    if (!(length > 0) && !(tp > 0)) return;
    for (size_t si = 0; si < surfaces.size(); ++si) {
        CoveredSurface& c = surfaces[si];
        if (c.positions.empty()) continue;
        const SurfaceGraph g = build_neighbours(c);
        if (length > 0) smooth_top(c, g, length);
        const double scale = std::max(s.depth, 3 * spacing);
        // Flecks are judged by the depth itself (a fleck is smaller than the depth across).
        if (tp > 0) gather_patches(c, g, tp, scale, s.depth * s.depth, mesh_min_thickness(s), common::hash_combine(s.seed, si));
        shed_flecks(c, g, s.depth, 0.75 * s.depth, std::cos(glm::radians(s.repose_deg)), mesh_min_thickness(s));
    }
}

}  // namespace snowfx::plugin::cover
