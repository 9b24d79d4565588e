#pragma once
// Angle wrapping, one definition for the localizer. Bounded for any input: a huge angle is reduced
// with remainder() in one step, not by a loop of 2 pi steps that never ends (1e300, inf); a non-finite
// angle stays NaN (callers validate their inputs and say where a bad one came from).
#include <cmath>
#include <numbers>
#include <limits>

namespace lanemap::loc {

inline constexpr double kPi = std::numbers::pi;

/// A heading or heading difference wrapped to (-pi, pi], radians; NaN for a non-finite angle.
inline double wrap_pi(double t) {
    if (!std::isfinite(t)) return std::nan("");
    if (t > kPi || t <= -kPi) t = std::remainder(t, 2 * kPi);
    if (t <= -kPi) t += 2 * kPi;
    return t;
}

/// A line's direction (no sense of travel) wrapped to (-pi/2, pi/2], radians; NaN when not finite.
template <typename T>
T wrap_half_turn(T a) {
    constexpr T pi = static_cast<T>(kPi);
    if (!std::isfinite(a)) return std::numeric_limits<T>::quiet_NaN();
    if (a > pi / 2 || a <= -pi / 2) a = std::remainder(a, pi);
    if (a <= -pi / 2) a += pi;
    return a;
}

} // namespace lanemap::loc
