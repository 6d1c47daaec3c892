// χ² p-values for the sampling tests: the regularised upper incomplete gamma
// function Q(a, x) (Numerical Recipes: series for x < a + 1, else the
// continued fraction); P(χ² ≥ c | k degrees of freedom) = Q(k/2, c/2).
#pragma once

#include <cmath>

namespace snowfx::test {

inline double gamma_q(double a, double x) {
    if (x < a + 1) {
        double sum = 1 / a, term = sum;
        for (int n = 1; n < 100000; ++n) { term *= x / (a + n); sum += term; if (term < sum * 1e-15) break; }
        return 1 - sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
    }
    double b = x + 1 - a, c = 1e300, d = 1 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        const double an = -i * (i - a);
        b += 2;
        d = an * d + b; if (std::abs(d) < 1e-300) d = 1e-300;
        c = b + an / c; if (std::abs(c) < 1e-300) c = 1e-300;
        d = 1 / d;
        const double del = d * c;
        h *= del;
        if (std::abs(del - 1) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace snowfx::test
