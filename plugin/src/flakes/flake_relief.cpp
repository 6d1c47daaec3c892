#include "flakes/flake_relief.h"

#include "abi/generator.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace snowfx::plugin::flakes {

ReliefSource parse_relief_source(const std::string& name) {
    if (name == "auto") return ReliefSource::Auto;
    if (name == "age") return ReliefSource::Age;
    if (name == "freeze") return ReliefSource::Freeze;
    throw InvalidArgument("relief: expected auto|age|freeze, got '" + name + "'");
}

FlakeRaster::FlakeRaster(const FlakeField& f, ReliefSource source) {
    L_ = int(std::ceil(2.0 * f.radius() / std::sqrt(3.0))) + 2;
    n_ = 2 * L_ + 1;
    beta_ = f.params().beta;
    const size_t n = size_t(n_) * n_;
    s_.resize(n);
    std::vector<int32_t> freeze(n);
    for (int q = -L_; q <= L_; ++q)
        for (int r = -L_; r <= L_; ++r) {
            s_[idx(q, r)] = f.s(q, r);
            freeze[idx(q, r)] = f.freeze_step(q, r);
        }
    // Lattice distance to the nearest non-ice cell (breadth-first from them).
    dist_.assign(n, 0.0f);
    std::vector<int32_t> d(n, -1);
    std::deque<int> queue;
    for (int q = -L_; q <= L_; ++q)
        for (int r = -L_; r <= L_; ++r)
            if (s_[idx(q, r)] < 1.0) { d[idx(q, r)] = 0; queue.push_back(idx(q, r)); }
    while (!queue.empty()) {
        const int i = queue.front();
        queue.pop_front();
        const int q = i / n_ - L_, r = i % n_ - L_;
        for (int k = 0; k < 6; ++k) {
            const int nq = q + kNeighbourDq[k], nr = r + kNeighbourDr[k];
            if (!in_grid(nq, nr) || d[idx(nq, nr)] >= 0) continue;
            d[idx(nq, nr)] = d[i] + 1;
            queue.push_back(idx(nq, nr));
        }
    }
    int dmax = 1;
    double age_max = 0;
    int steps = std::max(1, f.steps());
    const bool use_age = source == ReliefSource::Age || (source == ReliefSource::Auto && f.params().gamma > 0);
    for (size_t i = 0; i < n; ++i) {
        dist_[i] = float(d[i]);
        dmax = std::max(dmax, d[i]);
        if (s_[i] >= 1.0) age_max = std::max(age_max, s_[i] - 1.0);
    }
    relief_.assign(n, 0.0f);
    for (size_t i = 0; i < n; ++i) {
        if (s_[i] < 1.0) continue;
        double age;
        if (use_age) age = age_max > 0 ? (s_[i] - 1.0) / age_max : 0.0;
        else age = 1.0 - double(std::max(0, freeze[i])) / steps;
        relief_[i] = float(0.35 + 0.45 * std::sqrt(double(d[i]) / dmax) + 0.20 * age);
    }
}

namespace {
// Labels non-ice components: 0 = connected to the grid border (outside),
// 1.. = holes; ice cells get -1. Returns the hole sizes (index = label − 1).
std::vector<int> label_holes(int L, const std::vector<double>& s, std::vector<int32_t>& label) {
    const int n = 2 * L + 1;
    label.assign(s.size(), -2);
    for (size_t i = 0; i < s.size(); ++i)
        if (s[i] >= 1.0) label[i] = -1;
    std::vector<int> sizes, stack;
    auto flood = [&](int start, int id) {
        int size = 0;
        stack.assign(1, start);
        label[start] = id;
        while (!stack.empty()) {
            const int i = stack.back();
            stack.pop_back();
            ++size;
            const int q = i / n, r = i % n;
            for (int k = 0; k < 6; ++k) {
                const int nq = q + kNeighbourDq[k], nr = r + kNeighbourDr[k];
                if (nq < 0 || nr < 0 || nq >= n || nr >= n) continue;
                const int j = nq * n + nr;
                if (label[j] != -2) continue;
                label[j] = id;
                stack.push_back(j);
            }
        }
        return size;
    };
    flood(0, 0);  // the grid corner is always far field
    for (size_t i = 0; i < s.size(); ++i)
        if (label[i] == -2) sizes.push_back(flood(int(i), int(sizes.size()) + 1));
    return sizes;
}
}  // namespace

int FlakeRaster::hole_count() const {
    std::vector<int32_t> label;
    return int(label_holes(L_, s_, label).size());
}

int FlakeRaster::fill_holes_smaller_than(int cells) {
    std::vector<int32_t> label;
    const std::vector<int> sizes = label_holes(L_, s_, label);
    int filled = 0;
    for (int size : sizes) filled += size < cells;
    for (size_t i = 0; i < s_.size(); ++i) {
        if (label[i] <= 0 || sizes[label[i] - 1] >= cells) continue;
        s_[i] = 1.0;
        relief_[i] = 0.35f;
    }
    return filled;
}

}  // namespace snowfx::plugin::flakes
