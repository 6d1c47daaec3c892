// Which pixels a statistic looks at: a rectangle and/or a mask AOV.
//   --region x0,y0,x1,y1   pixel corners, half-open: x0 <= x < x1, y0 <= y < y1
//                          (y down from the top row, as in the EXR)
//   --mask AOV             pixels where channel AOV > 0.5 (a coverage mask)
//   --mask AOV=ID          pixels where round(AOV) == ID (an object-id AOV)
// AOV is a channel name ("object_id") or a layer whose first channel is used
// ("mask" finds "mask.Y" / "mask.R" ...).
#pragma once

#include "stats/exr_image.h"

#include <optional>
#include <string>
#include <vector>

namespace snowfx::stats {

struct Region { int x0 = 0, y0 = 0, x1 = 0, y1 = 0; };

struct MaskSpec {
    std::string aov;
    std::optional<long long> id;  // none: coverage > 0.5
};

// "x0,y0,x1,y1" -> Region; throws std::invalid_argument with the reason.
Region parse_region(const std::string& text);
// "AOV" or "AOV=ID"; throws std::invalid_argument.
MaskSpec parse_mask(const std::string& text);

// Selected pixels as a 0/1 vector of width*height. Throws ImageError when the
// region is outside the image or the AOV is missing.
std::vector<unsigned char> select_pixels(const ExrImage& image, const std::optional<Region>& region,
                                         const std::optional<MaskSpec>& mask);

}  // namespace snowfx::stats
