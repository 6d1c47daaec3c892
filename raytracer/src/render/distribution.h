// Piecewise-constant 1D and 2D distributions (pbrt's marginal/conditional
// CDF construction), for environment-map importance sampling.
#pragma once

#include <glm/glm.hpp>
#include <vector>

namespace snowfx::render {

class Distribution1D {
public:
    explicit Distribution1D(std::vector<float> f);
    // Continuous sample in [0, 1); *pdf is the density there; *offset the bin.
    float sample(float u, float* pdf, int* offset) const;
    float integral() const { return integral_; }
    int size() const { return int(f_.size()); }
    float value(int i) const { return f_[i]; }

private:
    std::vector<float> f_, cdf_;
    float integral_;
};

class Distribution2D {
public:
    // f: nu * nv values, row-major (v rows of u values).
    Distribution2D(const std::vector<float>& f, int nu, int nv);
    glm::vec2 sample(glm::vec2 u, float* pdf) const;
    float pdf(glm::vec2 uv) const;

private:
    std::vector<Distribution1D> conditional_;
    Distribution1D marginal_;
};

}  // namespace snowfx::render
