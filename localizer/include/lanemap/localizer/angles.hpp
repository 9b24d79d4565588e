#pragma once
// Angle wrapping, one definition for the localizer.

namespace lanemap::loc {

/// A heading or heading difference wrapped to (-pi, pi], radians.
inline double wrap_pi(double t) {
    constexpr double pi = 3.14159265358979323846;
    while (t > pi) t -= 2 * pi;
    while (t <= -pi) t += 2 * pi;
    return t;
}

/// A line's direction (no sense of travel) wrapped to (-pi/2, pi/2], radians.
template <typename T>
T wrap_half_turn(T a) {
    constexpr T pi = static_cast<T>(3.14159265358979323846);
    while (a > pi / 2) a -= pi;
    while (a <= -pi / 2) a += pi;
    return a;
}

} // namespace lanemap::loc
