// Our junction areas and carriageways against osm2streets' output on its own test cases
// (../shared/data/osm/junctions/<case>/): intersection polygons matched through osm_node_ids, road
// surfaces through osm_way_ids (area IoU of the union per way). osm2streets is a reference, not a
// gold standard: see generator/README.md for where we differ on purpose.
#include "lanemap/generator/generate.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/store.hpp"

#include <geos_c.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unistd.h>

using namespace lanemap;
namespace fs = std::filesystem;

namespace {

struct Geos {
    GEOSContextHandle_t h = GEOS_init_r();
    ~Geos() { GEOS_finish_r(h); }
};

using Ring = std::vector<Point2>;

GEOSGeometry* polygon(GEOSContextHandle_t h, const Ring& r) {
    if (r.size() < 4) return nullptr;
    GEOSCoordSequence* seq = GEOSCoordSeq_create_r(h, static_cast<unsigned>(r.size()), 2);
    for (unsigned i = 0; i < r.size(); ++i) GEOSCoordSeq_setXY_r(h, seq, i, r[i].x, r[i].y);
    GEOSGeometry* ring = GEOSGeom_createLinearRing_r(h, seq);
    if (!ring) return nullptr;
    GEOSGeometry* p = GEOSGeom_createPolygon_r(h, ring, nullptr, 0);
    GEOSGeometry* valid = GEOSMakeValid_r(h, p);
    GEOSGeom_destroy_r(h, p);
    return valid;
}

GEOSGeometry* union_all(GEOSContextHandle_t h, std::vector<GEOSGeometry*> parts) {
    parts.erase(std::remove(parts.begin(), parts.end(), nullptr), parts.end());
    if (parts.empty()) return nullptr;
    GEOSGeometry* coll = GEOSGeom_createCollection_r(h, GEOS_GEOMETRYCOLLECTION, parts.data(), static_cast<unsigned>(parts.size()));
    GEOSGeometry* u = GEOSUnaryUnion_r(h, coll);
    GEOSGeom_destroy_r(h, coll);
    return u;
}

double iou(GEOSContextHandle_t h, const GEOSGeometry* a, const GEOSGeometry* b) {
    if (!a || !b) return 0.0;
    GEOSGeometry* i = GEOSIntersection_r(h, a, b);
    GEOSGeometry* u = GEOSUnion_r(h, a, b);
    double ai = 0, au = 0;
    if (i) GEOSArea_r(h, i, &ai);
    if (u) GEOSArea_r(h, u, &au);
    GEOSGeom_destroy_r(h, i);
    GEOSGeom_destroy_r(h, u);
    return au > 0 ? ai / au : 0.0;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2.0;
}

Ring ring_of(const nlohmann::json& coords, const LocalProjection& proj) {
    Ring r;
    for (const auto& c : coords) r.push_back(proj.forward({c[0].get<double>(), c[1].get<double>()}));
    return r;
}

struct CaseResult {
    std::string name;
    std::vector<double> junction_iou, road_iou;
    /// Keyed by theirs: each of their intersections of three or more roads (Intersection, Fork) whose
    /// nodes lie on roads we draw, against the union of our areas sharing one of its nodes (0: none).
    std::vector<double> theirs_iou;
    std::map<std::string, int> missed_kinds; ///< their kinds of the intersections we have no area at
    int their_junctions = 0, our_junctions = 0;
};

} // namespace

// Measured 2026-12-21: junction 0.73 (454 junctions), road 0.55 (812 ways). Floors a little below, so
// a change that makes the geometry worse fails; see generator/README.md for why not higher.
constexpr double kRoadFloor = 0.50;
constexpr double kJunctionFloor = 0.68;
// Keyed by their intersections (three or more roads, ours missing counting 0): measured 2026-12-21 0.67
// over 469 (30 at 0); the issue asks for 0.6.
constexpr double kTheirJunctionFloor = 0.62;

TEST(Osm2Streets, JunctionAndRoadOverlap) {
    const fs::path root = fs::path(LANEMAP_DATA_DIR) / "osm" / "junctions";
    if (!fs::exists(root)) GTEST_SKIP() << "shared data missing: " << root;
    Geos geos;
    const auto h = geos.h;
    const fs::path tmp = fs::temp_directory_path() / ("lanemap-o2s-" + std::to_string(::getpid()));
    fs::create_directories(tmp);

    std::vector<CaseResult> results;
    std::vector<fs::path> dirs;
    for (const auto& d : fs::directory_iterator(root)) dirs.push_back(d.path());
    std::sort(dirs.begin(), dirs.end());
    for (const auto& dir : dirs) {
        const fs::path input = fs::exists(dir / "input.osm") ? dir / "input.osm" : dir / "input.osm.pbf";
        if (!fs::exists(input) || !fs::exists(dir / "geometry.json")) {
            std::printf("%-28s skipped: no input.osm/geometry.json\n", dir.filename().string().c_str());
            continue;
        }
        CaseResult res;
        res.name = dir.filename().string();
        gen::GenerateOptions opt;
        opt.input = input.string();
        opt.include_service = true; // osm2streets draws service roads too
        opt.output = (tmp / (res.name + ".sqlite")).string();
        opt.overwrite = true;
        const auto geometry = nlohmann::json::parse(std::ifstream(dir / "geometry.json"));
        if (geometry.value("country_code", "") == "GB" || geometry.value("country_code", "") == "AU" ||
            geometry.value("country_code", "") == "NZ") {
            opt.driving_side = DrivingSide::left;
        }
        if (fs::exists(dir / "boundary.json")) {
            const auto b = nlohmann::json::parse(std::ifstream(dir / "boundary.json"));
            Box box{1e9, 1e9, -1e9, -1e9};
            for (const auto& c : b["features"][0]["geometry"]["coordinates"][0]) {
                box.min_lon = std::min(box.min_lon, c[0].get<double>()), box.max_lon = std::max(box.max_lon, c[0].get<double>());
                box.min_lat = std::min(box.min_lat, c[1].get<double>()), box.max_lat = std::max(box.max_lat, c[1].get<double>());
            }
            opt.bbox = box;
        } else {
            opt.clip = false;
        }
        ASSERT_NO_THROW(gen::generate(opt)) << res.name;
        const Store store = Store::open(opt.output);
        const Box bounds = store.bounds();
        if (!bounds.valid()) continue;
        const LocalProjection proj({(bounds.min_lon + bounds.max_lon) / 2, (bounds.min_lat + bounds.max_lat) / 2});

        // Ours: junction polygons by node, carriageway outlines by way.
        std::map<std::int64_t, std::size_t> junction_of_node;
        std::set<std::int64_t> our_nodes; // graph nodes of the roads we draw
        store.for_each_road([&](const Road& r) { our_nodes.insert(r.from_node), our_nodes.insert(r.to_node); });
        std::vector<GEOSGeometry*> our_junctions;
        store.for_each_junction([&](const Junction& j) {
            Ring r;
            for (const auto& p : j.polygon) r.push_back(proj.forward(p));
            for (auto n : j.osm_node_ids) junction_of_node[n] = our_junctions.size();
            our_junctions.push_back(polygon(h, r));
        });
        res.our_junctions = static_cast<int>(our_junctions.size());
        std::map<std::int64_t, std::vector<Marking>> borders; // road id -> its two borders
        store.for_each_marking([&](const Marking& m) {
            if (m.kind == MarkingKind::border) borders[m.road_id].push_back(m);
        });
        std::map<std::int64_t, std::vector<GEOSGeometry*>> our_ways;
        std::set<std::int64_t> our_way_ids;
        store.for_each_road([&](const Road& r) {
            our_way_ids.insert(r.osm_way_id);
            auto it = borders.find(r.id);
            if (it == borders.end() || it->second.size() != 2) return;
            const auto& a = it->second[0].position < it->second[1].position ? it->second[0] : it->second[1];
            const auto& b = &a == &it->second[0] ? it->second[1] : it->second[0];
            Ring ring;
            for (const auto& p : a.geometry) ring.push_back(proj.forward(p));
            for (auto p = b.geometry.rbegin(); p != b.geometry.rend(); ++p) ring.push_back(proj.forward(*p));
            ring.push_back(ring.front());
            our_ways[r.osm_way_id].push_back(polygon(h, ring));
        });

        // Theirs.
        std::map<std::int64_t, std::vector<GEOSGeometry*>> their_ways;
        std::map<std::size_t, std::vector<GEOSGeometry*>> their_junctions; // keyed by our junction
        for (const auto& f : geometry["features"]) {
            const auto& p = f["properties"];
            if (f["geometry"]["type"] != "Polygon") continue;
            const std::string type = p.value("type", "");
            if (type == "intersection") {
                const auto ids = p.value("osm_node_ids", std::vector<std::int64_t>{});
                const std::string kind = p.value("intersection_kind", "");
                if ((kind == "Intersection" || kind == "Fork") && std::any_of(ids.begin(), ids.end(), [&](auto n) { return our_nodes.count(n) > 0; })) {
                    std::set<std::size_t> ours;
                    for (auto n : ids)
                        if (const auto it = junction_of_node.find(n); it != junction_of_node.end()) ours.insert(it->second);
                    std::vector<GEOSGeometry*> parts;
                    for (const auto k : ours) parts.push_back(our_junctions[k] ? GEOSGeom_clone_r(h, our_junctions[k]) : nullptr);
                    GEOSGeometry* mine = union_all(h, parts); // takes the parts
                    GEOSGeometry* theirs = polygon(h, ring_of(f["geometry"]["coordinates"][0], proj));
                    res.theirs_iou.push_back(iou(h, mine, theirs));
                    if (!mine) res.missed_kinds[kind + (p.contains("movements") ? " of " + std::to_string(p["movements"].size()) + " movements" : "")]++;
                    if (mine) GEOSGeom_destroy_r(h, mine);
                    if (theirs) GEOSGeom_destroy_r(h, theirs);
                }
                for (auto n : ids) {
                    auto it = junction_of_node.find(n);
                    if (it == junction_of_node.end()) continue;
                    their_junctions[it->second].push_back(polygon(h, ring_of(f["geometry"]["coordinates"][0], proj)));
                    break;
                }
            } else if (type == "road") {
                for (auto w : p.value("osm_way_ids", std::vector<std::int64_t>{})) {
                    if (our_way_ids.count(w)) their_ways[w].push_back(polygon(h, ring_of(f["geometry"]["coordinates"][0], proj)));
                }
            }
        }
        res.their_junctions = static_cast<int>(their_junctions.size());
        for (auto& [idx, polys] : their_junctions) {
            GEOSGeometry* u = union_all(h, polys);
            res.junction_iou.push_back(iou(h, our_junctions[idx], u));
            if (u) GEOSGeom_destroy_r(h, u);
        }
        for (auto& [way, polys] : their_ways) {
            GEOSGeometry* theirs = union_all(h, polys);
            GEOSGeometry* ours = our_ways.count(way) ? union_all(h, our_ways[way]) : nullptr;
            res.road_iou.push_back(iou(h, ours, theirs));
            if (theirs) GEOSGeom_destroy_r(h, theirs);
            if (ours) GEOSGeom_destroy_r(h, ours);
        }
        for (auto* g : our_junctions) if (g) GEOSGeom_destroy_r(h, g);
        results.push_back(std::move(res));
    }
    fs::remove_all(tmp);

    std::vector<double> all_j, all_r, case_j, case_r, all_t;
    std::printf("%-28s %8s %8s %12s %8s %10s %8s %12s %8s\n", "case", "ours", "matched", "junction IoU", "ways", "road IoU", "theirs",
                "their IoU", "missed");
    for (const auto& r : results) {
        const auto missed = std::count(r.theirs_iou.begin(), r.theirs_iou.end(), 0.0);
        std::printf("%-28s %8d %8d %12.2f %8zu %10.2f %8zu %12.2f %8ld\n", r.name.c_str(), r.our_junctions, r.their_junctions,
                    median(r.junction_iou), r.road_iou.size(), median(r.road_iou), r.theirs_iou.size(), median(r.theirs_iou),
                    static_cast<long>(missed));
        all_t.insert(all_t.end(), r.theirs_iou.begin(), r.theirs_iou.end());
        for (const auto& [k, n] : r.missed_kinds) std::printf("    missed: %d x %s\n", n, k.c_str());
        all_j.insert(all_j.end(), r.junction_iou.begin(), r.junction_iou.end());
        all_r.insert(all_r.end(), r.road_iou.begin(), r.road_iou.end());
        if (!r.junction_iou.empty()) case_j.push_back(median(r.junction_iou));
        if (!r.road_iou.empty()) case_r.push_back(median(r.road_iou));
    }
    std::printf("median over all: junction IoU %.2f (%zu junctions), road IoU %.2f (%zu ways); "
                "median of case medians: %.2f, %.2f\n",
                median(all_j), all_j.size(), median(all_r), all_r.size(), median(case_j), median(case_r));
    std::printf("keyed by theirs: junction IoU %.2f over %zu of their intersections (%ld with no area of ours)\n", median(all_t), all_t.size(),
                static_cast<long>(std::count(all_t.begin(), all_t.end(), 0.0)));
    ASSERT_GE(results.size(), 15u);
    // Floors: see generator/README.md ("Against osm2streets").
    EXPECT_GE(median(all_r), kRoadFloor);
    EXPECT_GE(median(all_j), kJunctionFloor);
    EXPECT_GE(median(all_t), kTheirJunctionFloor);
}
