// Upper tail of the binomial distribution, for "failures consistent with alpha".
#pragma once

#include <cmath>

namespace binomial {

// P(X >= k) for X ~ Binomial(n, p).
inline double upper_tail(int n, double p, int k) {
    double tail = 0;
    for (int j = k; j <= n; ++j)
        tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
                         j * std::log(p) + (n - j) * std::log1p(-p));
    return tail;
}

// Smallest k with P(X >= k) < `level`: seeing k or more failures in n runs
// at a true rate p happens less often than `level`.
inline int failure_bound(int n, double p, double level) {
    int k = 0;
    while (k <= n && upper_tail(n, p, k) >= level) ++k;
    return k;
}

}  // namespace binomial
