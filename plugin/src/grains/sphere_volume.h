// The volume of a sphere of radius r, 4/3 π r³: one spelling for every grain
// count, mass, rate and packing the grains derive from a radius.
#pragma once

#include "snowfx/common/constants.h"

namespace snowfx::plugin::grains {

inline constexpr double sphere_volume(double r) { return 4.0 / 3.0 * common::kPi * r * r * r; }
inline constexpr float sphere_volume(float r) { return 4.18879020f * r * r * r; }

}  // namespace snowfx::plugin::grains
