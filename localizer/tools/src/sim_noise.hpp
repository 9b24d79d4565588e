#pragma once
// Stable pseudo-random textures for the simulator: the same world point gives the same value in every
// frame and on every thread, so a drive can be rendered in parallel and repeated from its seed.
#include <cmath>
#include <cstdint>

namespace lanemap::loc::sim {

inline std::uint64_t mix64(std::uint64_t h) {
    h ^= h >> 30, h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 27, h *= 0x94D049BB133111EBull;
    return h ^ (h >> 31);
}

/// A value in [-1, 1] for an integer lattice point.
inline double hash11(long long x, long long y, std::uint64_t seed) {
    const std::uint64_t h = mix64(static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^ mix64(static_cast<std::uint64_t>(y) + seed));
    return static_cast<double>(h >> 40) / static_cast<double>(1ull << 23) - 1.0;
}

/// A value in [0, 1) for a key.
inline double unit(std::uint64_t key, std::uint64_t seed) { return static_cast<double>(mix64(key * 0x9E3779B97F4A7C15ull + seed) >> 11) / 9007199254740992.0; }

/// Smooth value noise in [-1, 1]: lattice values at integer points, interpolated with smoothstep.
inline double value_noise(double x, double y, std::uint64_t seed) {
    const double fx = std::floor(x), fy = std::floor(y);
    const long long ix = static_cast<long long>(fx), iy = static_cast<long long>(fy);
    double tx = x - fx, ty = y - fy;
    tx = tx * tx * (3 - 2 * tx), ty = ty * ty * (3 - 2 * ty);
    const double a = hash11(ix, iy, seed), b = hash11(ix + 1, iy, seed), c = hash11(ix, iy + 1, seed), d = hash11(ix + 1, iy + 1, seed);
    return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

/// Value noise of wavelength `scale` metres seen through a pixel footprint of `fp` metres: detail finer
/// than the pixel averages out instead of aliasing into speckle.
inline double texture(double x, double y, double scale, double fp, std::uint64_t seed) {
    const double keep = 1.0 - fp / scale;
    if (keep <= 0) return 0;
    return keep * value_noise(x / scale, y / scale, seed);
}

/// A standard normal draw from a key (Box-Muller on two hashed uniforms).
inline double gauss(std::uint64_t key, std::uint64_t seed) {
    const double u1 = unit(key, seed) + 1e-12, u2 = unit(key, seed ^ 0x5851F42D4C957F2Dull);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

/// A smooth 2D displacement field: each component value noise of wavelength `scale` metres, scaled so
/// the field's RMS length is `rms` metres.
class DisplacementField {
public:
    DisplacementField(double rms, double scale, std::uint64_t seed) : scale_(scale), seed_(seed) {
        if (rms <= 0) return;
        // The noise's own RMS, measured over many wavelengths (about 0.4 per component).
        double ss = 0;
        int n = 0;
        for (int i = 0; i < 64; ++i)
            for (int j = 0; j < 64; ++j) {
                const double x = i * 0.37, y = j * 0.41;
                const double a = value_noise(x, y, seed_), b = value_noise(x + 17.3, y - 9.1, seed_ + 1);
                ss += a * a + b * b, ++n;
            }
        gain_ = rms / std::sqrt(ss / n);
    }
    /// The displacement at world point p (any type with x, y), metres.
    template <typename P>
    P operator()(const P& p) const {
        if (gain_ == 0) return P{0, 0};
        const double u = p.x / scale_, v = p.y / scale_;
        return P{gain_ * value_noise(u, v, seed_), gain_ * value_noise(u + 17.3, v - 9.1, seed_ + 1)};
    }

private:
    double scale_, gain_ = 0;
    std::uint64_t seed_;
};

} // namespace lanemap::loc::sim
