#include "stats/compare.h"

#include "stats/channel_stats.h"

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace snowfx::stats {

double sidak_alpha(double alpha, uint64_t n) {
    if (n <= 1) return alpha;
    return -std::expm1(std::log1p(-alpha) / static_cast<double>(n));
}

double two_sided_p(double z) { return std::erfc(std::fabs(z) / std::sqrt(2.0)); }

double two_sided_p(double t, double dof) {
    if (!(dof < std::numeric_limits<double>::infinity())) return two_sided_p(t);
    if (std::isinf(t)) return 0.0;
    return 2 * boost::math::cdf(boost::math::complement(boost::math::students_t(dof), std::fabs(t)));
}

double welch_dof(double v1, double dof1, double v2, double dof2) {
    const double inf = std::numeric_limits<double>::infinity();
    const double a = dof1 < inf ? v1 * v1 / dof1 : 0.0, b = dof2 < inf ? v2 * v2 / dof2 : 0.0;
    if (a + b == 0) return inf;
    return (v1 + v2) * (v1 + v2) / (a + b);
}

namespace {

// |z| whose two-sided p equals `alpha` (bisection on erfc: monotone, exact enough).
double critical_z(double alpha) {
    double lo = 0, hi = 40;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (two_sided_p(mid) > alpha ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// z of a difference d with variance v; zero variance: 0 if equal, else inf.
double z_of(double d, double v) {
    if (v > 0) return d / std::sqrt(v);
    return d == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), d);
}

// The variance of the difference of two selection means, from the pixels'
// differences d_i = m_t,i - m_r,i themselves: under "no change" every d_i
// has mean 0 and the pixels are independent, so Σ d_i² / P² estimates the
// variance of Σ d_i / P without bias, whatever the files' variance channels
// say (an upper bound, as renders without replicas store, would cost power;
// an image without variance works too). The self-normalised sum
// Σ d_i / sqrt(Σ d_i²) is close to a standard normal for a selection of more
// than a few dozen pixels, and for symmetric d_i its tails are lighter than
// the normal's (Efron 1969), so the normal test does not over-reject.
struct Spread { double var_of_mean; };
Spread spread_of_differences(const EstimateImage& t, const EstimateImage& r, size_t c,
                             const std::vector<unsigned char>& sel) {
    double s2 = 0, P = 0;
    const std::vector<float>& mt = t.channels[c].mean;
    const std::vector<float>& mr = r.channels[c].mean;
    for (size_t i = 0; i < mt.size(); ++i) {
        if (!sel[i]) continue;
        const double d = double(mt[i]) - mr[i];
        s2 += d * d;
        ++P;
    }
    return {P > 0 ? s2 / (P * P) : 0.0};
}

// `few` with each pixel's variance raised to at least `many`'s scaled to
// `few`'s sample count, where `many` has more samples. A pixel's own estimate
// can be 0 when its few samples happen to agree (a horizon pixel whose 16
// samples all saw the sky), and a variance of 0 makes any difference
// significant. The variance of an unbiased Monte Carlo or scrambled-QMC mean
// falls at least as fast as 1/N, so v_few >= v_many · N_many / N_few: the
// better-sampled image gives a lower bound, and the estimate is kept above it.
EstimateImage floor_variance(const EstimateImage& few, const EstimateImage& many) {
    EstimateImage out = few;
    if (few.samples.empty() || many.samples.empty()) return out;
    for (size_t c = 0; c < out.channels.size(); ++c) {
        std::vector<float>& v = out.channels[c].var_of_mean;
        const std::vector<float>& vm = many.channels[c].var_of_mean;
        for (size_t i = 0; i < v.size(); ++i) {
            const float nf = few.samples[i], nm = many.samples[i];
            if (nf > 0 && nm > nf && std::isfinite(vm[i])) v[i] = std::max(v[i], vm[i] * (nm / nf));
        }
    }
    return out;
}

void check_compatible(const EstimateImage& t, const EstimateImage& r) {
    if (t.width != r.width || t.height != r.height)
        throw ImageError("images differ in size: " + std::to_string(t.width) + "x" + std::to_string(t.height) +
                         " vs " + std::to_string(r.width) + "x" + std::to_string(r.height));
    if (t.channels.size() != r.channels.size()) throw ImageError("images differ in channel count");
    if (!t.has_variance() || !r.has_variance())
        throw ImageError(std::string(t.has_variance() ? "reference" : "test") +
                         " image has no variance channels (variance.R... or sumsq.R... + spp): render it with "
                         "snowfx render, which writes them");
}

}  // namespace

CompareResult compare(const EstimateImage& test_image, const EstimateImage& ref_image,
                      const std::vector<unsigned char>& selected, const CompareOptions& opt) {
    check_compatible(test_image, ref_image);
    const EstimateImage test = floor_variance(test_image, ref_image), ref = floor_variance(ref_image, test_image);
    CompareResult res;
    res.width = test.width;
    res.height = test.height;
    const size_t n = static_cast<size_t>(test.width) * test.height;
    const size_t nc = test.channels.size();
    res.abs_z.assign(n, std::numeric_limits<float>::quiet_NaN());
    res.non_finite.assign(n, 0);

    // ---- per-pixel Z-tests
    PixelTest& pt = res.pixel_test;
    for (size_t i = 0; i < n; ++i) pt.pixels += selected[i] ? 1 : 0;
    pt.alpha_pixel = sidak_alpha(opt.alpha, pt.pixels * nc);
    pt.z_critical = critical_z(pt.alpha_pixel);
    for (size_t i = 0; i < n; ++i) {
        if (!selected[i]) continue;
        bool accept = true, finite = true, zero_var = false;
        double worst = 0;
        for (size_t c = 0; c < nc; ++c) {
            const double mt = test.channels[c].mean[i], mr = ref.channels[c].mean[i];
            const double vt = test.channels[c].var_of_mean[i], vr = ref.channels[c].var_of_mean[i];
            if (!std::isfinite(mt) || !std::isfinite(mr) || !std::isfinite(vt) || !std::isfinite(vr)) {
                finite = false;
                continue;
            }
            if (vt + vr == 0) zero_var = true;
            double z = std::fabs(z_of(mt - mr, vt + vr));
            // A t-test where the variances have finite degrees of freedom; only
            // needed past the normal critical value (t's tails are heavier). Its
            // p is kept as the normal |z| of the same p, for the heat map.
            if (z > pt.z_critical && std::isfinite(z)) {
                const double dof = welch_dof(vt, test.variance_dof, vr, ref.variance_dof);
                if (dof < std::numeric_limits<double>::infinity()) {
                    const double p = two_sided_p(z, dof);
                    z = p > 0 ? -boost::math::quantile(boost::math::normal(), 0.5 * p)
                              : std::numeric_limits<double>::infinity();
                }
            }
            worst = std::max(worst, z);
            if (two_sided_p(z) < pt.alpha_pixel) accept = false;
        }
        if (!finite) {
            ++pt.non_finite;
            accept = false;
            worst = std::numeric_limits<double>::infinity();
            res.non_finite[i] = 1;
        }
        if (zero_var) ++pt.zero_variance;
        if (accept) ++pt.accepted;
        res.abs_z[i] = static_cast<float>(worst);
    }
    pt.accepted_fraction = pt.pixels ? double(pt.accepted) / double(pt.pixels) : 0.0;
    pt.pass = pt.pixels > 0 && pt.accepted_fraction >= opt.min_accept_fraction;

    // ---- mean tests: the whole selection, then each grid region
    struct Where { std::string name; std::vector<unsigned char> sel; };
    std::vector<Where> wheres;
    wheres.push_back({"image", selected});
    const int g = opt.region_grid;
    if (g > 1) {
        for (int gy = 0; gy < g; ++gy)
            for (int gx = 0; gx < g; ++gx) {
                const int x0 = gx * test.width / g, x1 = (gx + 1) * test.width / g;
                const int y0 = gy * test.height / g, y1 = (gy + 1) * test.height / g;
                if (x1 <= x0 || y1 <= y0) continue;
                Where w{"region " + std::to_string(x0) + "," + std::to_string(y0) + "," + std::to_string(x1) +
                            "," + std::to_string(y1),
                        std::vector<unsigned char>(n, 0)};
                bool any = false;
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x) {
                        const size_t i = size_t(y) * test.width + x;
                        w.sel[i] = selected[i];
                        any |= selected[i] != 0;
                    }
                if (any) wheres.push_back(std::move(w));
            }
    }
    res.alpha_mean = sidak_alpha(opt.alpha, wheres.size() * nc);
    bool means_pass = true;
    for (const Where& w : wheres) {
        const auto st = channel_stats(test, w.sel);
        const auto sr = channel_stats(ref, w.sel);
        for (size_t c = 0; c < nc; ++c) {
            MeanTest m;
            m.where = w.name;
            m.channel = test.channels[c].name;
            m.pixels = std::min(st[c].pixels, sr[c].pixels);
            m.test_mean = st[c].mean;
            m.ref_mean = sr[c].mean;
            if (st[c].nan_count + st[c].inf_count + sr[c].nan_count + sr[c].inf_count > 0 || m.pixels == 0) {
                m.std_error = std::numeric_limits<double>::quiet_NaN();
                m.z = std::numeric_limits<double>::infinity();
                m.p_value = 0;
                m.pass = false;
            } else {
                const Spread sp = spread_of_differences(test, ref, c, w.sel);
                m.std_error = std::sqrt(sp.var_of_mean);
                m.z = z_of(m.test_mean - m.ref_mean, sp.var_of_mean);
                m.p_value = two_sided_p(m.z);
                m.pass = m.p_value >= res.alpha_mean;
            }
            means_pass &= m.pass;
            res.mean_tests.push_back(m);
        }
    }
    res.pass = pt.pass && means_pass;
    return res;
}

}  // namespace snowfx::stats
