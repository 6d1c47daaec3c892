// Text and JSON forms of statistics and comparisons (what `snowfx stats` and
// `snowfx compare` print). JSON numbers that are NaN/Inf print as null.
#pragma once

#include "stats/channel_stats.h"
#include "stats/compare.h"

#include <nlohmann/json.hpp>
#include <string>

namespace snowfx::stats {

nlohmann::json stats_json(const std::vector<ChannelStats>& stats, const std::string& variance_source);
std::string stats_text(const std::vector<ChannelStats>& stats, const std::string& variance_source);

nlohmann::json compare_json(const CompareResult& result, const CompareOptions& options);
// Failures first; at most `max_lines` mean tests listed (worst |z| first).
std::string compare_text(const CompareResult& result, const CompareOptions& options, int max_lines = 12);

}  // namespace snowfx::stats
