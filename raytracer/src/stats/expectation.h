// Assertions on image statistics, as written in a test:
//   mean(R)=0.80±4se     mean within 4 standard errors (from the stored variance)
//   mean(G)=0.5+-0.01    within an absolute tolerance ("+-" = "±")
//   max(B)=1±2%          within a relative tolerance
//   nan(R)=0   inf(G)=0  exact counts
// Statistics: mean, std_dev, min, max, nan, inf, pixels; channel in parentheses.
#pragma once

#include "stats/channel_stats.h"

#include <string>
#include <vector>

namespace snowfx::stats {

struct Expectation {
    std::string text;      // as written
    std::string stat;      // mean, std_dev, min, max, nan, inf, pixels
    std::string channel;
    double value = 0;
    double tolerance = 0;
    enum class Tol { kExact, kAbsolute, kRelative, kStdErrors } kind = Tol::kExact;
};

// Throws std::invalid_argument naming the expression and what was expected.
Expectation parse_expectation(const std::string& text);

struct ExpectationResult {
    bool pass = false;
    double measured = 0;
    double allowed = 0;    // |measured - value| must be <= allowed
    std::string message;   // one line: "mean(R) = 0.8012 (expected 0.80 ± 0.0040 = 4 se): ok"
};

// The channel must be among `stats`; throws std::invalid_argument otherwise.
ExpectationResult check_expectation(const Expectation& e, const std::vector<ChannelStats>& stats);

}  // namespace snowfx::stats
