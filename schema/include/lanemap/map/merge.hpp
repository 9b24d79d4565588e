#pragma once
// Merging maps generated region by region (lanemap merge, issue 18): each region's map is made from
// an extract of its core box plus a margin, so that everything near the core sees its whole
// neighbourhood; the merge keeps from each map what its core owns, once.
#include "lanemap/map/model.hpp"
#include "lanemap/map/store.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace lanemap {

/// The meta key a region's map records its core box in (`minlon,minlat,maxlon,maxlat`).
inline constexpr const char* kRegionCoreKey = "region_core";

/// Whether the core box owns point `p`: min edges inclusive, max edges exclusive, so that regions
/// sharing an edge never both own a point on it.
constexpr bool core_owns(const Box& core, const LonLat& p) {
    return p.lon >= core.min_lon && p.lon < core.max_lon && p.lat >= core.min_lat && p.lat < core.max_lat;
}
/// Where a road piece is owned: the point halfway along its centreline (degrees, planar: the same
/// bytes give the same point in every region's map).
LonLat road_anchor(const std::vector<LonLat>& line);
/// Where a junction is owned: the mean of its ring's corners (the closing point once).
LonLat junction_anchor(const std::vector<LonLat>& ring);

/// What one map gave the merge.
struct MergeInput {
    std::string path;
    std::optional<Box> core; ///< from the map's region_core; none: everything, not yet kept from another map
    std::int64_t roads = 0, markings = 0, junctions = 0, transverse = 0, symbols = 0, edits = 0;
    std::int64_t roads_elsewhere = 0;     ///< roads another core owns (or, without a core, already kept)
    std::int64_t junctions_elsewhere = 0; ///< likewise junctions
};

/// Appends maps into `out` (a new, empty map in a transaction the caller commits): roads whose
/// anchor the input's core owns (with their markings, paint across the road and symbols), junctions
/// likewise; an input without a core gives what no earlier input gave (roads by OSM way id and end
/// nodes, junctions by their nodes). Row ids are new; roads lying inside a junction point at the
/// junction kept for those nodes, whichever map gave it. Hand edits are kept, pointing at the merged
/// rows where those were kept, once each.
class MapMerge {
public:
    explicit MapMerge(Store& out);
    /// Every input must be of this build's schema, and no two inputs' cores may overlap. Throws
    /// InputError naming the file(s) otherwise.
    MergeInput add(const Store& in, const std::string& path);
    /// Roads' junctions, the spatial indexes, the lines' successors and the merged meta (sources,
    /// union of the clip boxes; the maps must agree on driving side, service roads and junction
    /// areas). Returns the meta keys the inputs disagreed on whose first value was kept.
    std::vector<std::string> finish();

private:
    Store& out_;
    std::vector<std::map<std::string, std::string>> metas_;
    std::vector<std::string> paths_;
    std::vector<Box> cores_;          ///< the cores seen so far
    std::vector<std::size_t> core_of_; ///< which input (index into paths_) each core is
    std::vector<std::pair<std::int64_t, std::string>> road_junctions_; ///< merged road id, its junction's nodes
    std::set<std::string> edit_keys_; ///< an edit's content, to keep it once
};

} // namespace lanemap
