#pragma once
// A metric projection with an explicit origin (Lanelet2 style).
//
// LocalProjection is a transverse Mercator projection (Krüger's series as GeographicLib has it, WGS84,
// scale 1 on the central meridian; evaluated here near the meridian, by GeographicLib beyond) whose
// central meridian and false northing are set by the origin. It is conformal, so offsets and angles
// measured in it are true on the ground, and it has no zone edges: the scale error stays below 1e-6
// within 9 km east or west of the origin, which covers any road, and a tile or city when the origin
// is its centre. UTM would add up to 4e-4 of scale error at zone edges and force a zone choice on
// roads that cross one.
#include "lanemap/map/model.hpp"

namespace lanemap {

/// A point in a local metric frame: x east, y north, metres.
struct Point2 {
    double x = 0.0;
    double y = 0.0;
};

class LocalProjection {
public:
    /// @param origin the origin, degrees WGS84; lat in (-90, 90). Throws InputError otherwise.
    explicit LocalProjection(LonLat origin);

    /// Geographic to local metres. @param p degrees WGS84.
    Point2 forward(LonLat p) const;
    /// Local metres to geographic degrees.
    LonLat reverse(Point2 p) const;

    LonLat origin() const { return origin_; }

private:
    LonLat origin_;
    double y0_ = 0.0; ///< northing of the origin on the central meridian, metres
};

} // namespace lanemap
