// Vector tiles: every marking comes back from the tiles within 1 cm (also across tile edges), the
// tiles give the same segments near a pose as the SpatiaLite map, corrupt tiles are named.
#include "lanemap/generator/generate.hpp"
#include "lanemap/generator/tiles_export.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/store.hpp"
#include "lanemap/map/tiles.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <unistd.h>

using namespace lanemap;
namespace fs = std::filesystem;

namespace {

struct Maps {
    fs::path dir;
    std::string sqlite, mbtiles;
    explicit Maps(const std::string& input, const std::string& tag) {
        dir = fs::temp_directory_path() / ("lanemap-tiles-" + tag + "-" + std::to_string(::getpid()));
        fs::create_directories(dir);
        sqlite = (dir / "map.sqlite").string();
        mbtiles = (dir / "map.mbtiles").string();
        gen::GenerateOptions g;
        g.input = input;
        g.output = sqlite;
        gen::generate(g);
        const Store s = Store::open(sqlite);
        gen::TilesOptions t;
        t.output = mbtiles;
        gen::export_tiles(s, t);
    }
    ~Maps() { fs::remove_all(dir); }
};

/// Worst distance (m) of a decoded vertex from the original line, and the decoded length.
void check_roundtrip(const std::string& input, const std::string& tag) {
    Maps maps(input, tag);
    const Store store = Store::open(maps.sqlite);
    TileReader reader(maps.mbtiles);
    EXPECT_EQ(reader.metadata().at("attribution"), "© OpenStreetMap contributors");
    std::map<std::int64_t, std::vector<TileLine>> pieces;
    for (const auto& id : reader.tiles()) {
        for (const auto& line : reader.tile(id))
            if (!line.across) pieces[line.marking_id].push_back(line);
    }
    int markings = 0, crossing_edges = 0;
    double worst = 0.0;
    store.for_each_marking([&](const Marking& m) {
        ++markings;
        const auto it = pieces.find(m.id);
        ASSERT_NE(it, pieces.end()) << "marking " << m.id << " missing from the tiles";
        if (it->second.size() > 1) ++crossing_edges;
        const LocalProjection proj(m.geometry[m.geometry.size() / 2]);
        Polyline orig;
        for (const auto& p : m.geometry) orig.push_back(proj.forward(p));
        double decoded = 0.0;
        for (const auto& piece : it->second) {
            EXPECT_EQ(piece.kind, m.kind);
            EXPECT_EQ(piece.style, m.style);
            EXPECT_EQ(piece.position, m.position);
            Polyline l;
            for (const auto& p : piece.geometry) {
                l.push_back(proj.forward(p));
                double d = 1e300;
                for (std::size_t i = 0; i + 1 < orig.size(); ++i) d = std::min(d, distance_to_segment(l.back(), orig[i], orig[i + 1]));
                worst = std::max(worst, d);
            }
            decoded += length(l);
        }
        // The pieces cover the line: their lengths add up to it (cuts at tile edges lose nothing).
        EXPECT_NEAR(decoded, length(orig), 0.01 * static_cast<double>(it->second.size()) + 0.01) << "marking " << m.id;
    });
    std::printf("%s: %d markings, %d cut by tile edges, worst vertex error %.4f m\n", tag.c_str(), markings, crossing_edges, worst);
    EXPECT_GT(markings, 0);
    EXPECT_LE(worst, 0.01);

    // Segments near poses: the same markings from the tiles as from SpatiaLite.
    int poses = 0;
    store.for_each_road([&](const Road& r) {
        if (poses >= 200 || r.junction_id) return;
        ++poses;
        const LonLat p = r.geometry[r.geometry.size() / 2];
        std::set<std::int64_t> a, b;
        for (const auto& s : store.segments_near(p, 50.0)) a.insert(s.marking_id);
        for (const auto& s : reader.segments_near(p, 50.0)) b.insert(s.marking_id);
        // A segment whose end points lie outside 50 m may be split at a tile edge inside it: the
        // tiles can find a few more, never fewer.
        for (auto id : a) EXPECT_TRUE(b.count(id)) << "marking " << id << " near pose of road " << r.id;
    });
}

} // namespace

TEST(Tiles, SampleTownRoundTrip) { check_roundtrip(std::string(LANEMAP_SOURCE_DIR) + "/samples/town.osm", "town"); }

// The lines across the road (the sample town's signals, stop sign, give-way sign and signalled
// crossing) come with the lane lines only when asked for, the same from the SpatiaLite map and from
// its tiles: a stop or give-way line as itself, a signalled crossing as its two edges, a zebra not.
TEST(Tiles, LinesAcrossTheRoadOnRequest) {
    Maps maps(std::string(LANEMAP_SOURCE_DIR) + "/samples/town.osm", "across");
    const Store store = Store::open(maps.sqlite);
    TileReader reader(maps.mbtiles);
    std::map<TransverseKind, int> kinds;
    std::map<std::int64_t, TransverseMarking> by_id;
    store.for_each_transverse([&](const TransverseMarking& t) { ++kinds[t.kind], by_id[t.id] = t; });
    ASSERT_GE(kinds[TransverseKind::stop_line], 4);
    ASSERT_GE(kinds[TransverseKind::crossing], 2);
    for (const auto& [id, t] : by_id) {
        const LonLat at{(t.geometry.front().lon + t.geometry.back().lon) / 2, (t.geometry.front().lat + t.geometry.back().lat) / 2};
        for (const bool across : {false, true}) {
            std::map<std::int64_t, int> from_store, from_tiles;
            for (const auto& g : store.segments_near(at, 5.0, across)) from_store[g.across ? g.marking_id : -1] += g.across;
            for (const auto& g : reader.segments_near(at, 5.0, across)) from_tiles[g.across ? g.marking_id : -1] += g.across;
            const int want = !across ? 0 : t.style == TransverseStyle::zebra ? 0 : t.style == TransverseStyle::lines ? 2 : 1;
            EXPECT_EQ(from_store.count(id) ? from_store[id] : 0, want) << "transverse " << id << " across " << across;
            EXPECT_EQ(from_tiles.count(id) ? from_tiles[id] : 0, want) << "transverse " << id << " across " << across << " (tiles)";
        }
    }
    // A signalled crossing's edges lie half its band either side of its line.
    for (const auto& [id, t] : by_id) {
        if (t.style != TransverseStyle::lines) continue;
        const LocalProjection proj(t.geometry.front());
        const Point2 a = proj.forward(t.geometry.front()), b = proj.forward(t.geometry.back());
        for (const auto& g : store.segments_near(t.geometry.front(), 5.0, true)) {
            if (!g.across || g.marking_id != id) continue;
            const double d = distance_to_segment(proj.forward(g.a), a, b);
            EXPECT_NEAR(d, t.depth / 2, 0.01);
        }
    }
}

TEST(Tiles, LiechtensteinRoundTrip) {
    const std::string path = std::string(LANEMAP_DATA_DIR) + "/osm/liechtenstein-2022-07.osm.pbf";
    if (!fs::exists(path)) GTEST_SKIP() << "shared data missing: " << path;
    check_roundtrip(path, "liechtenstein");
}

TEST(Tiles, TileGridRoundTrip) {
    const LonLat p{9.52, 47.14};
    double x = 0, y = 0;
    tile_coords(p, 15, x, y);
    const LonLat q = tile_lonlat(x, y, 15);
    EXPECT_NEAR(q.lon, p.lon, 1e-12);
    EXPECT_NEAR(q.lat, p.lat, 1e-12);
    const TileId t = tile_of(p, 15);
    EXPECT_EQ(t.x, static_cast<int>(x));
    EXPECT_EQ(t.y, static_cast<int>(y));
}

TEST(Tiles, CorruptTileIsNamed) {
    const fs::path dir = fs::temp_directory_path() / ("lanemap-tiles-bad-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string path = (dir / "bad.mbtiles").string();
    write_mbtiles(path, {{"format", "pbf"}, {"maxzoom", "15"}},
                  {{TileId{15, 17250, 11600}, std::string("\x1f\x8b\x08\x00garbage", 12)},
                   {TileId{15, 17251, 11600}, std::string("\x1a\x05\x0a\x03", 4)}});
    TileReader reader(path);
    try {
        reader.tile({15, 17250, 11600});
        FAIL() << "no error for a corrupt tile";
    } catch (const TileError& e) {
        EXPECT_NE(std::string(e.what()).find("15/17250/11600"), std::string::npos) << e.what();
    }
    EXPECT_THROW(reader.tile({15, 17251, 11600}), TileError);
    EXPECT_TRUE(reader.tile({15, 1, 1}).empty()); // no such tile: nothing, no error
    fs::remove_all(dir);
}
