#pragma once
// Planar polyline geometry in a local metric frame (see projection.hpp). Pure functions.
#include "lanemap/map/projection.hpp"

#include <vector>

namespace lanemap {

using Polyline = std::vector<Point2>;

/// Drops consecutive points closer than `tolerance` metres (duplicate nodes, zero-length segments).
/// A closed ring stays closed.
Polyline remove_duplicates(const Polyline& line, double tolerance = 1e-3);

/// Length in metres.
double length(const Polyline& line);

/// True when the first and last points coincide within 1 mm and the line has >= 4 points.
bool is_closed(const Polyline& line);

struct OffsetOptions {
    /// A join whose miter would reach further than miter_limit * |offset| from the vertex is bevelled.
    double miter_limit = 2.0;
    /// Loops formed where the offset is large against the segments (inside of sharp bends) are cut out.
    bool remove_loops = true;
};

/// The parallel line at `offset` metres (negative left, looking along the line). Miter joins up to
/// the limit, bevels beyond; self-intersection loops on the inner side of bends removed; closed rings
/// stay closed. Input should have no duplicate points (see remove_duplicates). Returns fewer than two
/// points only when the input has fewer than two.
Polyline offset_polyline(const Polyline& line, double offset, const OffsetOptions& options = {});

/// Parts of `line` inside the rectangle [min, max] (Liang-Barsky per segment).
std::vector<Polyline> clip_to_rect(const Polyline& line, Point2 min, Point2 max);

/// Distance from p to segment ab, metres.
double distance_to_segment(Point2 p, Point2 a, Point2 b);

} // namespace lanemap
