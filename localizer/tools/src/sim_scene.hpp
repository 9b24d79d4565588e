#pragma once
// The simulator's world around a route: the road surface (asphalt with its own brightness changes,
// repair patches, crack sealant, paint), what lies beside it (gutters, kerbs, pavements, verges, a
// tram track with rails, sleepers and ballast), trees and their shadows, poles, parked cars, and the
// sun that lights them. Everything is fixed in the world and drawn from the seed, so it stays put from
// frame to frame as it does on a real street.
#include "sim_paint.hpp"

#include "lanemap/localizer/route.hpp"
#include "lanemap/map/grid_cells.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace lanemap {
class Store;
}

namespace lanemap::loc::sim {

/// A box standing on the ground (a car, a pole, a tree trunk), world frame.
struct Solid {
    enum class Kind { car, pole, trunk };
    Kind kind = Kind::car;
    Point2 c;               ///< centre of the footprint, metres
    double heading = 0;     ///< radians, of the length axis
    double length = 4.3, width = 1.8, height = 1.5; ///< metres
    double lift = 0;        ///< the box starts this high above the ground (a car's underside), metres
    double tone = 120;      ///< body grey in full light
    std::uint64_t key = 0;
};

struct Sun {
    std::array<double, 3> dir{0, 0, 1}; ///< towards the sun, world frame (x east, y north, z up), unit
    double shade = 0.6;     ///< ground radiance in shadow over radiance in sun (ambient share)
    /// The ground offset of a shadow cast from height h, metres (zero when the sun is overhead).
    Point2 shadow_of_height(double h) const;
};

/// True where the ground point p is in the shadow of `s` under `sun` (the footprint swept along the
/// shadow's direction, as far as the box's top throws it).
bool in_shadow(const Solid& s, const Sun& sun, Point2 p);

class Scene {
public:
    /// `real`: the hard scene; otherwise the plain one of the first simulator (textured asphalt, paint,
    /// round shadows, poles). `distractors`: shadows, poles, trees, cars, sealant and the tram track.
    /// `line_error_m`: each painted line lies off its map line by its own error (sim_paint.hpp).
    /// `paint_share`: the share of the paint that is there (the `paint` fault, sim_paint.hpp).
    Scene(const Store& store, const LocalProjection& projection, const std::vector<RouteSample>& route, std::uint64_t seed, bool real,
          bool distractors, double line_error_m = 0.0, double paint_share = 1.0);

    /// Grey of the ground at world point (x, y) in full light of the nominal exposure (0-255 scale,
    /// may exceed it), seen through a pixel footprint of fp metres; includes the shadows of trees.
    double ground(double x, double y, double fp) const;
    /// Solids that stay in place (parked cars, poles, trunks).
    const std::vector<Solid>& solids() const { return solids_; }
    const Sun& sun() const { return sun_; }
    bool real() const { return real_; }

private:
    /// The ground beside the road, one piece per route step and side: u runs outward from the
    /// carriageway's edge line a-b.
    struct Band {
        Point2 a, b;
        double s0 = 0;     ///< along-road distance at a, metres
        int side = 1;      ///< +1 left of the route, -1 right
        double kerb = 0.3; ///< u of the gutter's inner edge (a parking strip lies before it)
        double walk = 2.5; ///< pavement width
        bool track = false, verge = true;
    };
    struct Stroke { // crack sealant
        Point2 a, b;
        double width = 0.05, tone = 45;
    };
    struct Patch { // a repair patch of other asphalt, an oriented rectangle
        Point2 a, b;
        double half = 1.0, delta = 10;
    };
    struct Crown { // a tree's shadow on the ground
        Point2 c;
        double r = 2.5;
        std::uint64_t key = 0;
    };
    double asphalt(double x, double y, double fp) const;
    double roadside(const Band& b, double u, double along, double x, double y, double fp) const;
    double shadow_factor(double x, double y) const;

    PaintIndex paint_;
    std::uint64_t seed_;
    bool real_, distractors_;
    double asphalt_tone_ = 95;
    Sun sun_;
    std::vector<Band> bands_;
    std::vector<Stroke> strokes_;
    std::vector<Patch> patches_;
    std::vector<Crown> crowns_;
    std::vector<Solid> solids_;
    SegmentCells band_cells_{4.0, 8.0}, stroke_cells_{2.0, 0.2}, patch_cells_{4.0, 2.0}, crown_cells_{4.0, 4.0};
};

} // namespace lanemap::loc::sim
