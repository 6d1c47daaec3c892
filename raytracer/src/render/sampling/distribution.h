// Piecewise-constant 1D and 2D distributions (pbrt's marginal/conditional
// CDF construction), for environment-map importance sampling.
// Sampling inverts the CDF through a guide table (the cutpoint method,
// Chen & Asau 1974): bucket k of u holds the last bin whose CDF is <= k/n,
// so the search is a step or two instead of a binary search with its
// mispredicted branches; it returns exactly the bin a binary search would.
// CDF and guide entries share one array and the density comes from the CDF
// step: a sample touches one or two cache lines (the sky is sampled at every
// bounce, and its tables do not stay in cache). A 2D distribution keeps its
// marginal and all its conditionals in one array: a sample is four dependent
// loads, not a chase through per-row vectors.
#pragma once

#include <glm/glm.hpp>
#include <algorithm>
#include <vector>

namespace snowfx::render {

namespace cdf {

struct Entry {
    float cdf;  // CDF at the start of bin i (entry n: 1)
    int guide;  // last bin whose CDF is <= i / n
};

// The n + 1 entries of the CDF of |f[0..n)| into e; returns the integral
// (the mean of |f|). All zero: a uniform CDF.
float build(const float* f, int n, Entry* e);

// Continuous sample in [0, 1) of the n-bin CDF e; *pdf (if set) is the
// density there, *offset the bin.
inline float sample(const Entry* e, int n, float u, float* pdf, int* offset) {
    // Last i with cdf[i] <= u (what upper_bound - 1 gives), from the guide:
    // step back in case u * n rounded up into the next bucket (rare), then
    // forward. The forward steps are usually 0 to 2 and random: two are
    // taken without branches (e[n].cdf = 1 > u stops them at n), a loop
    // takes any more (rare, so predicted).
    int i = e[std::clamp(int(u * float(n)), 0, n)].guide;
    while (i > 0 && e[i].cdf > u) --i;
    i += e[std::min(i + 1, n)].cdf <= u;
    i += e[std::min(i + 1, n)].cdf <= u;
    while (i < n && e[i + 1].cdf <= u) ++i;
    const int o = std::clamp(i, 0, n - 1);
    *offset = o;
    const float step = e[o + 1].cdf - e[o].cdf;  // = |f[o]| / (n integral)
    const float du = step > 0 ? (u - e[o].cdf) / step : u - e[o].cdf;
    if (pdf) *pdf = step * float(n);
    return std::min((o + du) / n, 0x1.fffffep-1f);
}

}  // namespace cdf

class Distribution1D {
public:
    explicit Distribution1D(std::vector<float> f);
    // Continuous sample in [0, 1); *pdf is the density there; *offset the bin.
    float sample(float u, float* pdf, int* offset) const {
        int o;
        const float x = cdf::sample(entries_.data(), int(f_.size()), u, pdf, &o);
        if (offset) *offset = o;
        return x;
    }
    // The bin sample(u) falls in (its offset), alone: for picking one of a few
    // items (lights), where the continuous value and the density are unused.
    int sample_bin(float u) const {
        const int n = int(f_.size());
        if (n > 8) {
            int o;
            sample(u, nullptr, &o);
            return o;
        }
        // The last i with cdf[i] <= u, as sample() finds it, clamped to n - 1:
        // the CDF is nondecreasing, so i counts the cdf[1..n-1] <= u. Counted
        // without a branch: the comparison is random per lane (a branch on it
        // mispredicts about half the time with a sun and a sky of similar power).
        int i = 0;
        for (int k = 1; k < n; ++k) i += entries_[size_t(k)].cdf <= u;
        return i;
    }
    // sample_bin(*u), and *u rescaled to its position within that bin, in
    // [0, 1): one uniform number both picks an item and samples it, so the
    // samples each item receives keep the stratification of the sequence u
    // came from (those of a bin chosen by an independent number are a random
    // subset of it: no better than independent samples).
    int sample_bin_remap(float* u) const {
        const int i = sample_bin(*u);
        const float lo = entries_[size_t(i)].cdf, width = entries_[size_t(i) + 1].cdf - lo;
        *u = width > 0 ? std::min((*u - lo) / width, 0x1.fffffep-1f) : 0.0f;
        return i;
    }
    float integral() const { return integral_; }
    int size() const { return int(f_.size()); }
    float value(int i) const { return f_[i]; }

private:
    std::vector<float> f_;
    std::vector<cdf::Entry> entries_;  // n + 1
    float integral_;
};

class Distribution2D {
public:
    // f: nu * nv values, row-major (v rows of u values).
    Distribution2D(const std::vector<float>& f, int nu, int nv);
    // Inline: sampling the sky takes one per light sample.
    glm::vec2 sample(glm::vec2 u, float* pdf) const {
        float pdfs[2];
        int v, iu;
        const float d1 = cdf::sample(entries_.data(), nv_, u.y, &pdfs[1], &v);
        const float d0 = cdf::sample(entries_.data() + row_offset(v), nu_, u.x, &pdfs[0], &iu);
        *pdf = pdfs[0] * pdfs[1];
        return {d0, d1};
    }
    float pdf(glm::vec2 uv) const;
    // pdf(uv) for the bin (iu, iv), as a flat table a caller can store next to its data.
    float bin_pdf(int iu, int iv) const;

private:
    // Entries of row v's conditional (after the marginal's nv + 1).
    size_t row_offset(int v) const { return size_t(nv_ + 1) + size_t(v) * size_t(nu_ + 1); }
    int nu_, nv_;
    std::vector<float> f_;               // nu * nv
    std::vector<cdf::Entry> entries_;    // marginal, then each row's conditional
    float marginal_integral_;
};

}  // namespace snowfx::render
