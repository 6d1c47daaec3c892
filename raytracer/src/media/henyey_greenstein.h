// Henyey–Greenstein phase function.
// Convention: mu = dot(w_in, w_out), both pointing along the direction of
// propagation (w_in is where the light travels before the event). g > 0 is
// forward scattering: <mu> = g. (pbrt-v4 passes w_o pointing back toward the
// previous vertex and so flips the sign; we do not.)
#pragma once

#include <glm/glm.hpp>

namespace snowfx::media {

// Density per unit mu on [-1, 1]: 1/2 (1-g^2) / (1 + g^2 - 2 g mu)^{3/2}.
double hg_density_mu(double mu, double g);
// Density per steradian: hg_density_mu / (2 pi).
double hg_pdf(double mu, double g);
// Cumulative distribution of mu: P(mu' <= mu).
double hg_cdf_mu(double mu, double g);
// Inverse CDF: u in [0,1) -> mu in [-1, 1].
double hg_sample_mu(double u, double g);
// A new propagation direction around w_in (unit), from two uniform numbers.
glm::dvec3 hg_sample_direction(const glm::dvec3& w_in, double g, double u1, double u2);
// Uniform direction on the sphere (the isotropic phase function).
glm::dvec3 sample_uniform_sphere(double u1, double u2);

// An orthonormal basis around a unit vector n (Duff et al. 2017).
void orthonormal_basis(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b);

}  // namespace snowfx::media
