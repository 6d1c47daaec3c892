#include "stats/channel_stats.h"

#include <cmath>
#include <limits>

namespace snowfx::stats {

std::vector<ChannelStats> channel_stats(const EstimateImage& est, const std::vector<unsigned char>& selected) {
    std::vector<ChannelStats> out;
    for (const ChannelEstimate& ch : est.channels) {
        ChannelStats s;
        s.name = ch.name;
        const bool has_var = !ch.var_of_mean.empty();
        // Two passes in pixel order (deterministic; the mean first keeps the
        // variance sum free of cancellation).
        double sum = 0, var_sum = 0;
        s.min = std::numeric_limits<double>::infinity();
        s.max = -s.min;
        for (size_t i = 0; i < ch.mean.size(); ++i) {
            if (!selected[i]) continue;
            const float v = ch.mean[i];
            if (std::isnan(v)) { ++s.nan_count; continue; }
            if (std::isinf(v)) { ++s.inf_count; continue; }
            if (has_var && !std::isfinite(ch.var_of_mean[i])) { ++s.nan_count; continue; }
            ++s.pixels;
            sum += v;
            if (v < s.min) s.min = v;
            if (v > s.max) s.max = v;
            if (has_var) {
                var_sum += ch.var_of_mean[i];
                if (ch.var_of_mean[i] == 0) ++s.zero_variance;
            }
        }
        if (s.pixels == 0) {
            const double nan = std::numeric_limits<double>::quiet_NaN();
            s.mean = s.std_dev = s.std_error = s.min = s.max = nan;
            out.push_back(s);
            continue;
        }
        const double P = static_cast<double>(s.pixels);
        s.mean = sum / P;
        double sq = 0;
        for (size_t i = 0; i < ch.mean.size(); ++i) {
            if (!selected[i] || !std::isfinite(ch.mean[i])) continue;
            if (has_var && !std::isfinite(ch.var_of_mean[i])) continue;
            const double d = ch.mean[i] - s.mean;
            sq += d * d;
        }
        s.std_dev = s.pixels > 1 ? std::sqrt(sq / (P - 1)) : 0.0;
        s.std_error = has_var ? std::sqrt(var_sum) / P : std::numeric_limits<double>::quiet_NaN();
        out.push_back(s);
    }
    return out;
}

}  // namespace snowfx::stats
