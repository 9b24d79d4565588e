#include "lanemap/map/projection.hpp"

#include "lanemap/map/error.hpp"

#include <GeographicLib/TransverseMercator.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <string>

namespace lanemap {
namespace {

const GeographicLib::TransverseMercator& tm() {
    // Scale 1 on the central meridian: a local frame, not UTM's 0.9996.
    static const GeographicLib::TransverseMercator proj(GeographicLib::Constants::WGS84_a(),
                                                        GeographicLib::Constants::WGS84_f(), 1.0);
    return proj;
}

// The same projection as GeographicLib's (Krüger's series to n^6, Karney 2011, "Transverse Mercator
// with an accuracy of a few nanometers"), for points near the central meridian, in radians. The
// generator projects every vertex of every way several times over; GeographicLib's Forward and
// Reverse also work out the convergence and scale, and reduce angles exactly in degrees, which a
// local frame does not need: this is about twice as fast. Within 30 degrees of the meridian and 89.5
// of the equator (any local frame) it agrees with GeographicLib within 6 nm (tests/unit/test_geometry.cpp);
// beyond, GeographicLib itself answers.
struct Kruger {
    double e = 0, A = 0; ///< eccentricity, rectifying radius (m)
    std::array<double, 6> alp{}, bet{}, chi_phi{};
    Kruger() {
        const double a = GeographicLib::Constants::WGS84_a(), f = GeographicLib::Constants::WGS84_f();
        e = std::sqrt(f * (2 - f));
        const double n = f / (2 - f), n2 = n * n, n3 = n2 * n, n4 = n3 * n, n5 = n4 * n, n6 = n5 * n;
        A = a / (1 + n) * (1 + n2 / 4 + n4 / 64 + n6 / 256);
        alp = {n / 2 - 2 * n2 / 3 + 5 * n3 / 16 + 41 * n4 / 180 - 127 * n5 / 288 + 7891 * n6 / 37800,
               13 * n2 / 48 - 3 * n3 / 5 + 557 * n4 / 1440 + 281 * n5 / 630 - 1983433 * n6 / 1935360,
               61 * n3 / 240 - 103 * n4 / 140 + 15061 * n5 / 26880 + 167603 * n6 / 181440,
               49561 * n4 / 161280 - 179 * n5 / 168 + 6601661 * n6 / 7257600,
               34729 * n5 / 80640 - 3418889 * n6 / 1995840,
               212378941 * n6 / 319334400};
        bet = {n / 2 - 2 * n2 / 3 + 37 * n3 / 96 - n4 / 360 - 81 * n5 / 512 + 96199 * n6 / 604800,
               n2 / 48 + n3 / 15 - 437 * n4 / 1440 + 46 * n5 / 105 - 1118711 * n6 / 3870720,
               17 * n3 / 480 - 37 * n4 / 840 - 209 * n5 / 4480 + 5569 * n6 / 90720,
               4397 * n4 / 161280 - 11 * n5 / 504 - 830251 * n6 / 7257600,
               4583 * n5 / 161280 - 108847 * n6 / 3991680,
               20648693 * n6 / 638668800};
        // The geodetic latitude from the conformal one, phi = chi + sum_j d_j sin(2 j chi) (the series in
        // n of Karney 2011): no iteration.
        chi_phi = {2 * n - 2 * n2 / 3 - 2 * n3 + 116 * n4 / 45 + 26 * n5 / 45 - 2854 * n6 / 675,
                   7 * n2 / 3 - 8 * n3 / 5 - 227 * n4 / 45 + 2704 * n5 / 315 + 2323 * n6 / 945,
                   56 * n3 / 15 - 136 * n4 / 35 - 1262 * n5 / 105 + 73814 * n6 / 2835,
                   4279 * n4 / 630 - 332 * n5 / 35 - 399572 * n6 / 14175,
                   4174 * n5 / 315 - 144838 * n6 / 6237,
                   601676 * n6 / 22275};
    }
    /// sum_j c_j sin(2 j z) for z = xi + i eta (Clenshaw): its real and imaginary parts.
    static std::pair<double, double> series(const std::array<double, 6>& c, double xi, double eta) {
        const double s2 = std::sin(2 * xi), c2 = std::cos(2 * xi);
        const double ex = std::exp(2 * eta), sh2 = 0.5 * (ex - 1 / ex), ch2 = 0.5 * (ex + 1 / ex);
        const double ar = 2 * c2 * ch2, ai = -2 * s2 * sh2; // 2 cos(2z)
        double y0r = 0, y0i = 0, y1r = 0, y1i = 0;
        for (int j = 5; j >= 0; --j) {
            const double tr = ar * y0r - ai * y0i - y1r + c[static_cast<std::size_t>(j)], ti = ar * y0i + ai * y0r - y1i;
            y1r = y0r, y1i = y0i, y0r = tr, y0i = ti;
        }
        const double sr = s2 * ch2, si = c2 * sh2; // sin(2z)
        return {y0r * sr - y0i * si, y0r * si + y0i * sr};
    }
    /// tan of the conformal latitude from tan of the geodetic one.
    double taup(double tau) const {
        const double t1 = std::sqrt(1 + tau * tau), sig = std::sinh(e * std::atanh(e * tau / t1));
        return tau * std::sqrt(1 + sig * sig) - sig * t1;
    }
    /// @param phi, lam radians (lam from the central meridian) -> x east, y north, metres.
    void forward(double phi, double lam, double& x, double& y) const {
        const double tp = taup(std::tan(phi)), cl = std::cos(lam), sl = std::sin(lam);
        const double xip = std::atan2(tp, cl), etap = std::asinh(sl / std::sqrt(tp * tp + cl * cl));
        const auto [re, im] = series(alp, xip, etap);
        y = A * (xip + re), x = A * (etap + im);
    }
    /// metres -> phi, lam radians.
    void reverse(double x, double y, double& phi, double& lam) const {
        const double xi = y / A, eta = x / A;
        const auto [re, im] = series(bet, xi, eta);
        const double xip = xi - re, etap = eta - im;
        const double s = std::sinh(etap), c = std::cos(xip);
        const double tp = std::sin(xip) / std::sqrt(s * s + c * c);
        lam = std::atan2(s, c);
        // The geodetic latitude from the conformal one, by its series (Clenshaw's sum).
        const double chi = std::atan(tp), s2 = std::sin(2 * chi), c2 = 2 * std::cos(2 * chi);
        double b0 = 0, b1 = 0;
        for (int j = 5; j >= 0; --j) {
            const double t = c2 * b0 - b1 + chi_phi[static_cast<std::size_t>(j)];
            b1 = b0, b0 = t;
        }
        phi = chi + s2 * b0;
    }
};

const Kruger& kruger() {
    static const Kruger k;
    return k;
}

constexpr double deg = std::numbers::pi / 180.0;
constexpr double max_lat = 89.5, max_dlon = 30.0; ///< where Kruger answers (degrees)

/// A longitude (or a difference of two, each in [-180, 180]) into [-180, 180], degrees.
double wrap180(double lon) { return lon > 180.0 ? lon - 360.0 : (lon < -180.0 ? lon + 360.0 : lon); }

} // namespace

LocalProjection::LocalProjection(LonLat origin) : origin_(origin) {
    if (!(origin.lat > -90.0 && origin.lat < 90.0) || !(origin.lon >= -180.0 && origin.lon <= 180.0)) {
        throw InputError("projection origin out of range: lon=" + std::to_string(origin.lon) +
                         " lat=" + std::to_string(origin.lat));
    }
    y0_ = forward(origin_).y; // y0_ is 0 here: the origin's northing on the meridian
}

Point2 LocalProjection::forward(LonLat p) const {
    Point2 out;
    const double dlon = wrap180(p.lon - origin_.lon);
    if (std::fabs(p.lat) < max_lat && std::fabs(dlon) < max_dlon) kruger().forward(p.lat * deg, dlon * deg, out.x, out.y);
    else tm().Forward(origin_.lon, p.lat, p.lon, out.x, out.y);
    out.y -= y0_;
    return out;
}

LonLat LocalProjection::reverse(Point2 p) const {
    LonLat out;
    const double y = p.y + y0_;
    // A cheap bound first (2000 km either side of the meridian, short of the poles): points beyond it
    // go to GeographicLib without the series tried; within it the angles decide.
    if (std::fabs(p.x) < 2.0e6 && std::fabs(y) < 9.9e6) {
        double phi = 0, lam = 0;
        kruger().reverse(p.x, y, phi, lam);
        if (std::fabs(phi) < max_lat * deg && std::fabs(lam) < max_dlon * deg) {
            out.lat = phi / deg;
            out.lon = wrap180(origin_.lon + lam / deg);
            return out;
        }
    }
    tm().Reverse(origin_.lon, p.x, y, out.lat, out.lon);
    return out;
}

} // namespace lanemap
