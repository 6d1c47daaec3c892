#include "render/distribution.h"

#include <algorithm>
#include <cmath>

namespace snowfx::render {

Distribution1D::Distribution1D(std::vector<float> f) : f_(std::move(f)), entries_(f_.size() + 1) {
    const size_t n = f_.size();
    std::vector<float> cdf(n + 1);
    cdf[0] = 0;
    for (size_t i = 0; i < n; ++i) cdf[i + 1] = cdf[i] + std::abs(f_[i]) / n;
    integral_ = cdf[n];
    if (integral_ == 0)
        for (size_t i = 1; i <= n; ++i) cdf[i] = float(i) / n;
    else
        for (size_t i = 1; i <= n; ++i) cdf[i] /= integral_;
    size_t bin = 0;
    for (size_t k = 0; k <= n; ++k) {
        const float u = float(k) / float(n);
        while (bin + 1 <= n && cdf[bin + 1] <= u) ++bin;
        entries_[k] = {cdf[k], int(bin)};
    }
}

Distribution2D::Distribution2D(const std::vector<float>& f, int nu, int nv)
    : marginal_([&] {
          std::vector<float> m(nv);
          for (int v = 0; v < nv; ++v) {
              double s = 0;
              for (int u = 0; u < nu; ++u) s += std::abs(f[size_t(v) * nu + u]);
              m[v] = float(s / nu);
          }
          return m;
      }()) {
    conditional_.reserve(nv);
    for (int v = 0; v < nv; ++v)
        conditional_.emplace_back(std::vector<float>(f.begin() + size_t(v) * nu, f.begin() + size_t(v + 1) * nu));
}

float Distribution2D::bin_pdf(int iu, int iv) const {
    if (marginal_.integral() == 0) return 1.0f;
    return std::abs(conditional_[iv].value(iu)) / marginal_.integral();
}

float Distribution2D::pdf(glm::vec2 p) const {
    const int nu = conditional_[0].size(), nv = marginal_.size();
    const int iu = std::clamp(int(p.x * nu), 0, nu - 1);
    const int iv = std::clamp(int(p.y * nv), 0, nv - 1);
    return bin_pdf(iu, iv);
}

}  // namespace snowfx::render
