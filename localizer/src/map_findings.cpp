// Where the map and the camera disagree, from a trajectory's rows (localizer.hpp): the report of
// `lanemap localize --report`, for the editor's review and for scripts.
#include "lanemap/localizer/localizer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lanemap::loc {

namespace {

// The stretches of consecutive frames where value(row) is finite (gaps of up to `gap` frames
// bridged, `min_frames` at least), each with the median of the values.
template <typename Value>
void stretches(const std::vector<TrajRow>& rows, int min_frames, int gap, const char* kind, Value value, std::vector<MapFinding>& out) {
    std::vector<double> offsets;
    MapFinding cur;
    int last = -1000000; // index in rows of the stretch's last frame
    auto close = [&]() {
        if (cur.frames >= min_frames) {
            std::nth_element(offsets.begin(), offsets.begin() + static_cast<long>(offsets.size() / 2), offsets.end());
            cur.offset_m = offsets[offsets.size() / 2];
            out.push_back(cur);
        }
        cur = MapFinding{};
        offsets.clear();
    };
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const TrajRow& r = rows[i];
        const double v = value(r);
        if (!std::isfinite(v)) continue;
        if (cur.frames > 0 && static_cast<int>(i) - last > gap + 1) close();
        if (cur.frames == 0) {
            cur.kind = kind;
            cur.from_frame = r.frame, cur.from_time = r.time;
        } else {
            // The drive between the last frame and this one (frames in a gap included).
            for (auto j = static_cast<std::size_t>(last) + 1; j <= i; ++j)
                cur.length_m += std::hypot(rows[j].x - rows[j - 1].x, rows[j].y - rows[j - 1].y);
        }
        for (auto j = cur.frames == 0 ? i : static_cast<std::size_t>(last) + 1; j <= i; ++j) cur.path.push_back({rows[j].lon, rows[j].lat});
        cur.to_frame = r.frame, cur.to_time = r.time;
        ++cur.frames;
        offsets.push_back(v);
        last = static_cast<int>(i);
    }
    if (cur.frames > 0) close();
}

} // namespace

std::vector<MapFinding> map_findings(const std::vector<TrajRow>& rows, int min_frames, int gap) {
    std::vector<MapFinding> out;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    stretches(rows, min_frames, gap, "map_offset", [&](const TrajRow& r) { return r.fallback == Fallback::map_disagrees ? r.map_offset : nan; }, out);
    // A dashed line is out of view for up to a second between its dashes: bridge 10 frames.
    stretches(rows, min_frames, std::max(gap, 10), "line_not_in_map", [](const TrajRow& r) { return r.unmapped_line; }, out);
    std::stable_sort(out.begin(), out.end(), [](const MapFinding& a, const MapFinding& b) { return a.from_frame < b.from_frame; });
    return out;
}

std::string findings_geojson(const std::vector<MapFinding>& findings, const std::string& credit) {
    nlohmann::ordered_json fc{{"type", "FeatureCollection"}, {"attribution", credit}, {"features", nlohmann::ordered_json::array()}};
    for (const auto& f : findings) {
        nlohmann::ordered_json coords = nlohmann::ordered_json::array();
        for (const auto& p : f.path) coords.push_back({std::round(p[0] * 1e8) / 1e8, std::round(p[1] * 1e8) / 1e8});
        if (coords.size() == 1) coords.push_back(coords[0]);
        const std::string where = std::to_string(std::lround(std::fabs(f.offset_m) * 100)) + " cm " + (f.offset_m > 0 ? "left" : "right");
        nlohmann::ordered_json props{{"kind", f.kind}, {"from_frame", f.from_frame}, {"to_frame", f.to_frame}, {"frames", f.frames},
                                     {"from_time_s", f.from_time}, {"to_time_s", f.to_time}, {"length_m", std::round(f.length_m * 10) / 10},
                                     {"offset_m", std::round(f.offset_m * 1000) / 1000},
                                     {"note", f.kind == "line_not_in_map"
                                                  ? "a line of paint " + where + " of the car that the map does not have (restriped, or a line missing)"
                                                  : "the map's lines lie " + where + " of the paint seen"}};
        fc["features"].push_back({{"type", "Feature"}, {"properties", props}, {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}});
    }
    return fc.dump(1) + "\n";
}

} // namespace lanemap::loc
