#include "render/distribution.h"

#include <algorithm>
#include <cmath>

namespace snowfx::render {

Distribution1D::Distribution1D(std::vector<float> f) : f_(std::move(f)), cdf_(f_.size() + 1) {
    const size_t n = f_.size();
    cdf_[0] = 0;
    for (size_t i = 0; i < n; ++i) cdf_[i + 1] = cdf_[i] + std::abs(f_[i]) / n;
    integral_ = cdf_[n];
    if (integral_ == 0)
        for (size_t i = 1; i <= n; ++i) cdf_[i] = float(i) / n;
    else
        for (size_t i = 1; i <= n; ++i) cdf_[i] /= integral_;
}

float Distribution1D::sample(float u, float* pdf, int* offset) const {
    const int n = int(f_.size());
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
    const int o = std::clamp(int(it - cdf_.begin()) - 1, 0, n - 1);
    if (offset) *offset = o;
    float du = u - cdf_[o];
    if (cdf_[o + 1] - cdf_[o] > 0) du /= cdf_[o + 1] - cdf_[o];
    if (pdf) *pdf = integral_ > 0 ? std::abs(f_[o]) / integral_ : 1.0f;
    return std::min((o + du) / n, 0x1.fffffep-1f);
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

glm::vec2 Distribution2D::sample(glm::vec2 u, float* pdf) const {
    float pdfs[2];
    int v;
    const float d1 = marginal_.sample(u.y, &pdfs[1], &v);
    const float d0 = conditional_[v].sample(u.x, &pdfs[0], nullptr);
    *pdf = pdfs[0] * pdfs[1];
    return {d0, d1};
}

float Distribution2D::pdf(glm::vec2 p) const {
    const int nu = conditional_[0].size(), nv = marginal_.size();
    const int iu = std::clamp(int(p.x * nu), 0, nu - 1);
    const int iv = std::clamp(int(p.y * nv), 0, nv - 1);
    if (marginal_.integral() == 0) return 1.0f;
    return conditional_[iv].value(iu) / marginal_.integral();
}

}  // namespace snowfx::render
