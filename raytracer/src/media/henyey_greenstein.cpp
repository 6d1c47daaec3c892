#include "media/henyey_greenstein.h"
#include "snowfx/common/constants.h"

#include <algorithm>
#include <cmath>

namespace snowfx::media {

namespace {
using common::kPi;
// Below this |g| the inverse CDF loses precision (division by 2g); the
// distribution is then uniform in mu to within O(g).
constexpr double kIsotropicG = 1e-4;
}  // namespace

double hg_density_mu(double mu, double g) {
    double denom = 1.0 + g * g - 2.0 * g * mu;
    return 0.5 * (1.0 - g * g) / (denom * std::sqrt(denom));
}

double hg_pdf(double mu, double g) { return hg_density_mu(mu, g) / (2.0 * kPi); }

double hg_cdf_mu(double mu, double g) {
    if (std::abs(g) < kIsotropicG) return 0.5 * (mu + 1.0);
    // Integral of the density from -1 to mu.
    double a = 1.0 + g * g;
    double f = (1.0 - g * g) / (2.0 * g) * (1.0 / std::sqrt(a - 2.0 * g * mu) - 1.0 / (1.0 + g));
    return std::clamp(f, 0.0, 1.0);
}

double hg_sample_mu(double u, double g) {
    if (std::abs(g) < kIsotropicG) return std::clamp(1.0 - 2.0 * (1.0 - u), -1.0, 1.0);
    double q = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
    return std::clamp((1.0 + g * g - q * q) / (2.0 * g), -1.0, 1.0);
}

void orthonormal_basis(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b) {
    double sign = std::copysign(1.0, n.z);
    double a = -1.0 / (sign + n.z);
    double c = n.x * n.y * a;
    t = glm::dvec3(1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = glm::dvec3(c, sign + n.y * n.y * a, -n.y);
}

glm::dvec3 hg_sample_direction(const glm::dvec3& w_in, double g, double u1, double u2) {
    double mu = hg_sample_mu(u1, g);
    double sin_theta = std::sqrt(std::max(0.0, 1.0 - mu * mu));
    double phi = 2.0 * kPi * u2;
    glm::dvec3 t, b;
    orthonormal_basis(w_in, t, b);
    return glm::normalize(mu * w_in + sin_theta * (std::cos(phi) * t + std::sin(phi) * b));
}

glm::dvec3 sample_uniform_sphere(double u1, double u2) {
    double z = 1.0 - 2.0 * u1;
    double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    double phi = 2.0 * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace snowfx::media
