// bench_render --ab NAME: two versions of the render compared in one frame.
// On this VM two binaries timed one after the other cannot show a 10 %
// change (the machine's speed drifts by tens of % over minutes), and whole
// frames of A and B alternated in one process still differ by ±5-10 % pair
// to pair (its speed changes within seconds: docs/ray-rate.md, "Comparing
// two versions"). Here both versions are in one binary behind the switch
// render::kAbSwitch names (the change under test reads
// render::t_ab_variant), and the tiles of each frame alternate between them
// in a checkerboard (render::g_ab), each tile's thread CPU time added to
// its variant's: A and B interleave every ~0.3 ms, so both see the same
// machine state. The checkerboard's two colours are not the same pixels, so
// frames come in pairs with the colours swapped: with c_even, c_odd the two
// colours' costs, frame 1 times A·c_even and B·c_odd, frame 2 B·c_even and
// A·c_odd, and sqrt(B1 B2 / (A1 A2)) = B / A. NAME "aa" runs A on both
// colours: the spread of its ratios is the noise floor a change must beat.
// Whole frames of A and of B are rendered first and compared bit for bit
// (every layer of the film), so a change meant to keep the image says whether it did.
#pragma once

#include "harness/harness.h"
#include "render/api.h"
#include "render/integrator/integrator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace snowfx::bench {

// Film values (every layer, bit for bit) that differ between a and b.
inline size_t differing_values(const render::Film& a, const render::Film& b) {
    size_t n = 0;
    for (const auto& [name, la] : a.layers) {
        const auto it = b.layers.find(name);
        if (it == b.layers.end() || it->second.data.size() != la.data.size()) return SIZE_MAX;
        for (size_t i = 0; i < la.data.size(); ++i)
            n += std::memcmp(&la.data[i], &it->second.data[i], sizeof(float)) != 0;
    }
    return n + (a.layers.size() != b.layers.size());
}

// The q-quantile of v (linear between order statistics).
inline double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double x = q * double(v.size() - 1);
    const size_t i = size_t(x);
    return i + 1 < v.size() ? v[i] + (x - double(i)) * (v[i + 1] - v[i]) : v.back();
}

// `render_frame(threads)` renders the bench frame; `pairs` checkerboard frame
// pairs per thread count, after the two whole frames of the bit check.
inline void ab_compare(Run& opt, const std::string& name, int pairs,
                       const std::function<render::Film(int threads)>& render_frame) {
    const bool aa = name == "aa";
    if (!aa && (name.empty() || name != render::kAbSwitch))
        throw Error("ab: expected \"aa\" or the switch under test (\"" + std::string(render::kAbSwitch) +
                    "\"; \"\": none), got \"" + name + "\"");
    if (pairs < 2) throw Error("ab_pairs: expected >= 2");
    render::AbTest& ab = render::g_ab;
    ab.a_only = aa;
    // Whole frames of A, then B: the bit check.
    auto whole = [&](int variant) {
        ab.checkerboard = false;
        ab.frame_variant = variant;
        return render_frame(1);
    };
    const size_t diff = differing_values(whole(0), whole(1));
    std::printf("ab %s: whole frames of A and B %s (%zu values of all layers differ)\n", name.c_str(),
                diff == 0 ? "bit-identical" : "DIFFER", diff);
    opt.figure("A and B film values that differ", double(diff), "values");
    // One checkerboard frame with A on the even tiles (even_variant 0) or on
    // the odd ones: the CPU seconds of each variant's tiles.
    auto checkerboard = [&](int even_variant, int threads, double t[2]) {
        ab.checkerboard = true;
        ab.frame_variant = even_variant;
        ab.ns[0] = 0;
        ab.ns[1] = 0;
        render_frame(threads);
        for (int v = 0; v < 2; ++v) t[v] = 1e-9 * double(ab.ns[v].load());
    };
    for (int threads : {1, 2}) {
        std::vector<double> ratio;
        double a_total = 0, b_total = 0;
        for (int i = 0; i < pairs; ++i) {
            double t1[2], t2[2];
            const int first = i % 2;  // which colour A takes first alternates too
            checkerboard(first, threads, t1);
            checkerboard(1 - first, threads, t2);
            ratio.push_back(std::sqrt(t1[1] * t2[1] / (t1[0] * t2[0])));
            a_total += t1[0] + t2[0];
            b_total += t1[1] + t2[1];
            std::printf("ab %s, threads %d, pair %d: tiles' CPU A %.3f + %.3f s, B %.3f + %.3f s | B/A %.4f\n",
                        name.c_str(), threads, i + 1, t1[0], t2[0], t1[1], t2[1], ratio.back());
        }
        const double q1 = quantile(ratio, 0.25), q3 = quantile(ratio, 0.75);
        std::printf("ab %s, threads %d, %d pairs: B/A tiles' CPU median %.4f (quartiles %.4f-%.4f, extremes "
                    "%.4f-%.4f; totals %.4f)\n",
                    name.c_str(), threads, pairs, median(ratio), q1, q3, *std::min_element(ratio.begin(), ratio.end()),
                    *std::max_element(ratio.begin(), ratio.end()), b_total / a_total);
        const std::string t = std::to_string(threads) + (threads == 1 ? " thread: " : " threads: ");
        opt.figure(t + "B/A tiles' CPU time (median of frame pairs)", median(ratio), "x");
        opt.figure(t + "B/A tiles' CPU time (interquartile range)", q3 - q1, "x");
    }
    ab.checkerboard = ab.a_only = false;
    ab.frame_variant = 0;
}

}  // namespace snowfx::bench
