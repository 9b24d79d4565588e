#include "lanemap/localizer/map_source.hpp"

#include "lanemap/map/credit.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/store.hpp"
#include "lanemap/map/tiles.hpp"

#include <cmath>
#include <stdexcept>
#include <filesystem>

namespace lanemap::loc {
namespace {

class StoreSource : public MapSource {
public:
    explicit StoreSource(const std::string& path) : store_(Store::open(path, Store::Mode::read_only)) {}
    std::vector<MapSegment> segments_near(LonLat p, double r, bool across) override { return store_.segments_near(p, r, across); }
    std::string kind() const override { return "spatialite"; }
    std::optional<LineAccuracy> accuracy() const override { return read_accuracy(store_.all_meta()); }
    std::string attribution() const override { return read_credit(store_).attribution; }

private:
    Store store_;
};

class TileSource : public MapSource {
public:
    explicit TileSource(const std::string& path) : reader_(path, 64) {}
    std::vector<MapSegment> segments_near(LonLat p, double r, bool across) override { return reader_.segments_near(p, r, across); }
    std::string kind() const override { return "mbtiles"; }
    std::optional<LineAccuracy> accuracy() const override { return read_accuracy(reader_.metadata()); }
    std::string attribution() const override {
        const auto meta = reader_.metadata();
        const auto it = meta.find("attribution");
        return it != meta.end() ? it->second : SourceCredit::osm().attribution;
    }

private:
    TileReader reader_;
};

} // namespace

std::unique_ptr<MapSource> open_map_source(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError("map '" + path + "' is a directory, not a map");
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError("map '" + path + "' does not exist");
    if (is_mbtiles(path)) return std::make_unique<TileSource>(path);
    return std::make_unique<StoreSource>(path);
}

LocalMap::LocalMap(MapSource& source, const LocalProjection& projection, double radius_m, double refresh_m, bool across)
    : source_(source), projection_(projection), radius_(radius_m), refresh_(refresh_m), across_(across) {}

const std::vector<IcpSegment>& LocalMap::around(const Point2& p) {
    if (have_ && std::hypot(p.x - centre_.x, p.y - centre_.y) < refresh_) return segments_;
    ++queries_;
    centre_ = p;
    have_ = true;
    try {
        const auto segs = source_.segments_near(projection_.reverse(p), radius_, across_);
        segments_.clear();
        segments_.reserve(segs.size());
        for (const auto& s : segs) {
            if (s.style == MarkingStyle::none) continue; // unpainted edges are not seen
            const auto a = projection_.forward(s.a), b = projection_.forward(s.b);
            segments_.push_back({{a.x, a.y}, {b.x, b.y}, s.style == MarkingStyle::dashed});
        }
    } catch (const std::runtime_error& e) { // lanemap::Error and TileError
        ++errors_;
        last_error_ = e.what();
        // Keep the last good segments; retry at the next refresh distance.
    }
    return segments_;
}

} // namespace lanemap::loc
