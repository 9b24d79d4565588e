#include "lanemap/map/projection.hpp"

#include "lanemap/map/error.hpp"

#include <GeographicLib/TransverseMercator.hpp>

#include <cmath>
#include <string>

namespace lanemap {
namespace {

const GeographicLib::TransverseMercator& tm() {
    // Scale 1 on the central meridian: a local frame, not UTM's 0.9996.
    static const GeographicLib::TransverseMercator proj(GeographicLib::Constants::WGS84_a(),
                                                        GeographicLib::Constants::WGS84_f(), 1.0);
    return proj;
}

} // namespace

LocalProjection::LocalProjection(LonLat origin) : origin_(origin) {
    if (!(origin.lat > -90.0 && origin.lat < 90.0) || !(origin.lon >= -180.0 && origin.lon <= 180.0)) {
        throw InputError("projection origin out of range: lon=" + std::to_string(origin.lon) +
                         " lat=" + std::to_string(origin.lat));
    }
    double x = 0.0;
    tm().Forward(origin_.lon, origin_.lat, origin_.lon, x, y0_);
}

Point2 LocalProjection::forward(LonLat p) const {
    Point2 out;
    tm().Forward(origin_.lon, p.lat, p.lon, out.x, out.y);
    out.y -= y0_;
    return out;
}

LonLat LocalProjection::reverse(Point2 p) const {
    LonLat out;
    tm().Reverse(origin_.lon, p.x, p.y + y0_, out.lat, out.lon);
    return out;
}

} // namespace lanemap
