#pragma once
// Planar polyline geometry in a local metric frame (see projection.hpp). Pure functions.
#include "lanemap/map/projection.hpp"

#include <optional>
#include <utility>
#include <vector>

namespace lanemap {

using Polyline = std::vector<Point2>;

/// Drops consecutive points closer than `tolerance` metres (duplicate nodes, zero-length segments).
/// A closed ring stays closed.
Polyline remove_duplicates(const Polyline& line, double tolerance = 1e-3);

/// Drops vertices where the line turns back by more than 120 degrees over a segment shorter than
/// `max_length` metres (what offsetting a very short segment on the inside of a bend leaves).
Polyline remove_reversals(Polyline line, double max_length = 0.5);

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

/// offset_polyline's vertices with the arclength of the source vertex each came from (loop corners
/// carry the arclength where their loop began), before near-duplicates are merged.
std::vector<std::pair<Point2, double>> offset_polyline_with_arclength(const Polyline& line, double offset,
                                                                     const OffsetOptions& options = {});

/// Parts of `line` inside the rectangle [min, max] (Liang-Barsky per segment).
std::vector<Polyline> clip_to_rect(const Polyline& line, Point2 min, Point2 max);

/// The part of a closed ring (first point == last, or taken as closed) inside the rectangle [min, max]
/// (Sutherland-Hodgman against its four sides): a closed ring again, empty when none of it is inside.
/// A concave ring that leaves and re-enters gives one ring with edges along the rectangle's side.
Polyline clip_ring_to_rect(const Polyline& ring, Point2 min, Point2 max);

/// Douglas-Peucker: the line's vertices that keep it within `tolerance` (its units) of the original;
/// the end points always stay (a closed ring stays closed).
Polyline simplify(const Polyline& line, double tolerance);

/// Twice the signed area of a ring (shoelace; positive counter-clockwise with y up).
double twice_signed_area(const Polyline& ring);

/// Where segments ab and cd meet (crossing, or for collinear overlaps the first shared point of cd).
std::optional<Point2> segment_intersection(Point2 a, Point2 b, Point2 c, Point2 d);

/// Distance from p to segment ab, metres.
double distance_to_segment(Point2 p, Point2 a, Point2 b);
/// Distance from p to the nearest point of the line (or ring), metres; 1e300 for a line of fewer
/// than two points.
double distance_to_polyline(const Polyline& line, Point2 p);

/// The point at arclength s along the line (clamped to its ends).
Point2 point_at(const Polyline& line, double s);
/// The unit direction of the line at arclength s; at a vertex (within a centimetre) the bisector of
/// the segments meeting there, so that paint across the road at a bend stands square to both. (1, 0)
/// for a line without length.
Point2 tangent_at(const Polyline& line, double s);
/// The part of the line between arclengths s0 < s1 (clamped); empty when s1 - s0 < 1e-6.
Polyline cut(const Polyline& line, double s0, double s1);
/// Arclength of the point of the line closest to p.
double arclength_of(const Polyline& line, Point2 p);
/// Arclength of the first crossing of a with b along a, and the point; nullopt when they do not meet.
std::optional<std::pair<double, Point2>> first_intersection(const Polyline& a, const Polyline& b);
/// Convex hull, counter-clockwise, closed (first == last).
Polyline convex_hull(std::vector<Point2> points);
/// Signed area (positive counter-clockwise) of a closed ring, square metres.
double ring_area(const Polyline& ring);

} // namespace lanemap
