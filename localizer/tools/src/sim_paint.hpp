#pragma once
// The simulator's paint: the map's marking lines as painted on the road, with real dash patterns and,
// on real-looking frames, worn, faded and partly missing paint.
#include "lanemap/map/grid_cells.hpp"
#include "lanemap/map/model.hpp"
#include "lanemap/map/projection.hpp"

#include <cstdint>
#include <vector>

namespace lanemap {
class Store;
}

namespace lanemap::loc::sim {

struct DashPattern {
    double dash = 3.0, gap = 9.0; ///< metres
};

/// Dash patterns of lane lines in use: Germany in towns (3 m of paint, 6 m gap; RMS 2019) and on rural
/// roads and motorways (6 m / 12 m), the United States (10 ft / 30 ft, MUTCD 3A.06). A drive picks one
/// from its seed.
DashPattern dash_pattern_for(std::uint64_t seed);

struct PaintLook {
    double tone = 200;  ///< grey of fresh paint in full light
    double wear = 0;    ///< 0 fresh .. 1 gone; worn paint is patchy, not uniformly faint
};

/// One straight piece of a painted line.
struct PaintSeg {
    Point2 a, b;
    double s0 = 0;        ///< arclength of a along its marking, metres
    double width = 0.12;  ///< metres
    bool dashed = false;
    double dash = 0, gap = 0; ///< its own dash pattern, metres (paint across the road); 0: the lane lines'
    double offset = 0;    ///< lateral shift (double lines: +-0.1 m)
    PaintLook look;
    std::uint64_t key = 0; ///< for this line's own wear texture and error
};

class PaintIndex {
public:
    /// line_error_m: each line lies off its map line by its own error, metres RMS (a part fixed for the
    /// line, a part that changes over 80 m along it): a real map's lanes are not the paint's.
    /// present_share: the share of the paint that is there (the `paint` fault); the rest is gone in
    /// stretches of tens of metres across the whole road (resurfaced, covered, worn away).
    PaintIndex(std::vector<PaintSeg> segs, DashPattern dashes, bool worn, std::uint64_t seed, double line_error_m = 0.0,
               double present_share = 1.0);
    /// Paint at world point (px, py) seen through a pixel footprint fp (metres): cover in [0, 1]
    /// (1 = the pixel is all paint) and the paint's tone.
    struct Sample {
        double cover = 0, tone = 0;
    };
    Sample at(double px, double py, double fp) const;

private:
    std::vector<PaintSeg> segs_;
    DashPattern dashes_;
    bool worn_ = false;
    std::uint64_t seed_ = 0;
    double line_error_ = 0;
    double gone_below_ = -1e300; ///< paint is gone where the stretch field is below this
    SegmentCells cells_; ///< 2 m cells, paint up to 0.5 m (and three times the line error) beside its segment
};

/// The painted lines of every marking in `store` (style none is not painted) and the paint across the
/// road (stop lines their depth wide, give-way lines dashed 0.5 m / 0.25 m, a zebra's 0.5 m stripes
/// over its band, a signalled crossing's dashed edges), in the projection's frame.
/// With `worn`, each line gets its own tone (fresh to faded) and wear (most lines a little, some much).
PaintIndex paint_from(const Store& store, const LocalProjection& projection, bool worn, std::uint64_t seed, double line_error_m = 0.0,
                      double present_share = 1.0);

/// The field that decides where paint is gone under the `paint` fault: smooth over about 40 m.
double paint_stretch_field(double x, double y, std::uint64_t seed);

} // namespace lanemap::loc::sim
