// Mathematical constants, in double and float.
//
// Shared by the plugin and the renderer (header-only, no dependency on either
// side) so that no file spells π again. Each float value is the double's
// nearest float (the literal is written out so the float is exact, not a
// conversion at run time).
#pragma once

namespace snowfx::common {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2 * kPi;
inline constexpr double kHalfPi = kPi / 2;
inline constexpr double kInvPi = 1 / kPi;
inline constexpr double kInv2Pi = 1 / (2 * kPi);
inline constexpr double kInv4Pi = 1 / (4 * kPi);
inline constexpr double kDegToRad = kPi / 180;
inline constexpr double kRadToDeg = 180 / kPi;

inline constexpr float kPiF = 3.14159265358979323846f;
inline constexpr float kTwoPiF = 6.28318530717958647692f;
inline constexpr float kHalfPiF = 1.57079632679489661923f;
inline constexpr float kInvPiF = 0.31830988618379067154f;
inline constexpr float kInv2PiF = 0.15915494309189533577f;
inline constexpr float kInv4PiF = 0.07957747154594766788f;
inline constexpr float kDegToRadF = 0.01745329251994329577f;

}  // namespace snowfx::common
