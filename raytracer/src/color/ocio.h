// Colour management through OpenColorIO and our shipped config.ocio
// (scene_linear = linear Rec.709; display sRGB with views "Standard" and
// "ACES 1.0 SDR"). Loaded once; processors cached; thread-safe.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace snowfx::color {

// Path of the config in use: $SNOWFX_OCIO if set, else the shipped raytracer/config.ocio.
std::string config_path();

// Views of the sRGB display, in config order.
std::vector<std::string> views();

// Applies scene_linear -> display (sRGB) through `view` to interleaved RGB in place.
// Throws std::runtime_error naming the view when it does not exist.
void apply_view(float* rgb, size_t pixels, const std::string& view);

// Converts interleaved RGB from `colorspace` (any name or alias of the config) to
// scene_linear in place. Throws std::runtime_error naming an unknown colour space.
void to_scene_linear(float* rgb, size_t pixels, const std::string& colorspace);

}  // namespace snowfx::color
