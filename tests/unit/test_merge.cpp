// lanemap merge's rules on real SpatiaLite files: who owns a road or junction, each kept once,
// roads inside a junction pointing at the kept one, successors across the border, meta.
#include "lanemap/map/error.hpp"
#include "lanemap/map/merge.hpp"
#include "lanemap/map/meta_values.hpp"
#include "lanemap/map/store.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

using namespace lanemap;

namespace {
using test::TempDir;

Road road(std::int64_t way, std::int64_t from, std::int64_t to, std::vector<LonLat> g) {
    Road r;
    r.osm_way_id = way;
    r.highway = "residential";
    r.tags_json = R"({"highway":"residential"})";
    r.layout.lanes = {{LaneType::travel, Direction::backward, 3.0}, {LaneType::travel, Direction::forward, 3.0}};
    r.layout.markings = {{MarkingKind::border, MarkingStyle::solid, -3}, {MarkingKind::middle, MarkingStyle::dashed, 0}, {MarkingKind::border, MarkingStyle::solid, 3}};
    r.layout.width = 6;
    r.layout.forward = r.layout.backward = 1;
    r.geometry = std::move(g);
    r.from_node = from, r.to_node = to;
    return r;
}

/// The same little network in every region's map, as a region's generate would write it: a road
/// west of lon 9.5 (1 -> 2), one east of it (2 -> 3) whose middle line runs on from the first's, a
/// junction at 3 east of it with a short road (3 -> 4) inside it, a stop line and an arrow on the
/// east road, and one hand edit.
void write_region(const std::string& path, std::optional<Box> core, const std::string& side = "right") {
    Store s = Store::create(path);
    Transaction tx(s);
    Junction j;
    j.osm_node_ids = {3, 4};
    j.degree = 3;
    j.kind = JunctionKind::T;
    j.polygon = {{9.5200, 47.0995}, {9.5215, 47.0995}, {9.5215, 47.1005}, {9.5200, 47.1005}, {9.5200, 47.0995}};
    s.insert_junction(j);
    Road west = road(10, 1, 2, {{9.48, 47.1}, {9.49, 47.1}});
    Road east = road(11, 2, 3, {{9.49, 47.1}, {9.52, 47.1}});
    Road inside = road(12, 3, 4, {{9.5200, 47.1}, {9.5210, 47.1}});
    inside.junction_id = j.id;
    for (Road* r : {&west, &east, &inside}) s.insert_road(*r);
    for (Road* r : {&west, &east}) {
        Marking m;
        m.road_id = r->id;
        m.osm_way_id = r->osm_way_id;
        m.kind = MarkingKind::middle;
        m.style = MarkingStyle::dashed;
        m.position = 1;
        m.geometry = r->geometry;
        s.insert_marking(m);
    }
    TransverseMarking t;
    t.road_id = east.id;
    t.osm_node_id = 3;
    t.geometry = {{9.519, 47.09997}, {9.519, 47.10003}};
    t.source = "highway=stop";
    s.insert_transverse(t);
    SurfaceSymbol y;
    y.road_id = east.id;
    y.osm_way_id = 11;
    y.value = "left";
    y.at = {9.5185, 47.10001};
    s.insert_symbol(y);
    Edit e;
    e.time = "2026-12-20T10:00:00Z";
    e.object = "marking";
    e.object_id = 2;
    e.action = "modify";
    e.osm_way_id = 11;
    e.position = 1;
    e.before_json = "{}";
    e.after_json = "{}";
    s.insert_edit(e);
    s.set_meta("driving_side", side);
    s.set_meta("source_file", "r.osm.pbf");
    if (core) s.set_meta(kRegionCoreKey, exact_box_text(*core)); // as generate --region writes it
    s.rebuild_successors();
    tx.commit();
}

struct Merged {
    std::vector<MergeInput> inputs;
    std::vector<std::string> disagreed;
};

Merged merge(const std::string& out, const std::vector<std::string>& paths) {
    Merged m;
    Store o = Store::create(out);
    Transaction tx(o);
    MapMerge merge(o);
    for (const auto& p : paths) {
        const Store in = Store::open(p);
        m.inputs.push_back(merge.add(in, p));
    }
    m.disagreed = merge.finish();
    tx.commit();
    return m;
}
} // namespace

TEST(Merge, ACoreOwnsItsMinEdgesNotItsMaxEdges) {
    const Box west{-180, -90, 9.5, 90}, east{9.5, -90, 180, 90};
    const LonLat on_edge{9.5, 47.1};
    EXPECT_FALSE(core_owns(west, on_edge));
    EXPECT_TRUE(core_owns(east, on_edge));
    EXPECT_TRUE(core_owns(west, {9.4999999, 47.1}));
}

TEST(Merge, AnchorsAreHalfwayAndTheRingsMean) {
    // An L: 3 units east, 1 north; halfway along (2 units) lies on the first leg.
    const auto a = road_anchor({{0, 0}, {3, 0}, {3, 1}});
    EXPECT_DOUBLE_EQ(a.lon, 2.0);
    EXPECT_DOUBLE_EQ(a.lat, 0.0);
    const auto c = junction_anchor({{0, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}});
    EXPECT_DOUBLE_EQ(c.lon, 1.0);
    EXPECT_DOUBLE_EQ(c.lat, 1.0);
}

TEST(Merge, EachRowOnceFromTheMapWhoseCoreOwnsIt) {
    TempDir tmp("merge-test");
    write_region(tmp.file("w.sqlite"), Box{-180, -90, 9.5, 90});
    write_region(tmp.file("e.sqlite"), Box{9.5, -90, 180, 90});
    const auto m = merge(tmp.file("all.sqlite"), {tmp.file("w.sqlite"), tmp.file("e.sqlite")});
    ASSERT_EQ(m.inputs.size(), 2u);
    EXPECT_EQ(m.inputs[0].roads, 1);            // the west road
    EXPECT_EQ(m.inputs[0].roads_elsewhere, 2);
    EXPECT_EQ(m.inputs[0].junctions, 0);
    EXPECT_EQ(m.inputs[1].roads, 2);            // east and the one inside the junction
    EXPECT_EQ(m.inputs[1].junctions, 1);
    EXPECT_EQ(m.inputs[1].transverse, 1);
    EXPECT_EQ(m.inputs[1].symbols, 1);
    const Store all = Store::open(tmp.file("all.sqlite"));
    const auto c = all.counts();
    EXPECT_EQ(c.roads, 3);
    EXPECT_EQ(c.markings, 2);
    EXPECT_EQ(c.junctions, 1);
    EXPECT_EQ(c.transverse, 1);
    EXPECT_EQ(c.symbols, 1);
    // The road inside the junction points at the merged junction; the west line runs on into the east one.
    std::int64_t junction = 0;
    all.for_each_junction([&](const Junction& j) { junction = j.id; });
    all.for_each_road([&](const Road& r) {
        if (r.osm_way_id == 12) EXPECT_EQ(r.junction_id, junction);
        else EXPECT_EQ(r.junction_id, 0);
    });
    EXPECT_EQ(all.successors().size(), 1u);
    // One edit (both maps had it), pointing at the merged east line.
    int edits = 0;
    all.for_each_edit([&](const Edit& e) {
        ++edits;
        EXPECT_EQ(e.osm_way_id, 11);
    });
    EXPECT_EQ(edits, 1);
    // The spatial index holds every row: a query near the east road finds its line.
    EXPECT_FALSE(all.segments_near({9.505, 47.1}, 20).empty());
    EXPECT_EQ(all.meta("generator").value_or(""), "lanemap merge");
    EXPECT_FALSE(all.meta(kRegionCoreKey).has_value());
    EXPECT_EQ(all.meta("merged_maps").value_or(""), "2");
}

TEST(Merge, AMapWithoutACoreGivesOnlyWhatIsNotThere) {
    TempDir tmp("merge-test");
    write_region(tmp.file("w.sqlite"), Box{-180, -90, 9.5, 90});
    write_region(tmp.file("whole.sqlite"), std::nullopt);
    const auto m = merge(tmp.file("all.sqlite"), {tmp.file("w.sqlite"), tmp.file("whole.sqlite")});
    EXPECT_EQ(m.inputs[1].roads, 2);
    EXPECT_EQ(m.inputs[1].roads_elsewhere, 1); // the west road, kept from the first map
    EXPECT_EQ(Store::open(tmp.file("all.sqlite")).counts().roads, 3);
}

TEST(Merge, MapsForDifferentDrivingSidesAreRefused) {
    TempDir tmp("merge-test");
    write_region(tmp.file("w.sqlite"), Box{-180, -90, 9.5, 90});
    write_region(tmp.file("e.sqlite"), Box{9.5, -90, 180, 90}, "left");
    EXPECT_THROW(merge(tmp.file("all.sqlite"), {tmp.file("w.sqlite"), tmp.file("e.sqlite")}), InputError);
}

TEST(Merge, ARoadInAJunctionNoCoreHoldsIsAnError) {
    TempDir tmp("merge-test");
    // Only the west region: the junction (east) is owned by nobody, the road inside it neither; the
    // east road is not kept. Nothing points at a missing junction, so this merges.
    write_region(tmp.file("w.sqlite"), Box{-180, -90, 9.5, 90});
    EXPECT_NO_THROW(merge(tmp.file("a.sqlite"), {tmp.file("w.sqlite")}));
    // A core that owns the road inside the junction but not the junction itself is not a tiling.
    write_region(tmp.file("odd.sqlite"), Box{9.5, -90, 9.5207, 90});
    EXPECT_THROW(merge(tmp.file("b.sqlite"), {tmp.file("odd.sqlite")}), InputError);
}

TEST(Merge, OverlappingCoresAreRefused) {
    TempDir tmp("merge-test");
    write_region(tmp.file("w.sqlite"), Box{-180, -90, 9.5, 90});
    write_region(tmp.file("w2.sqlite"), Box{9.4, -90, 180, 90});
    EXPECT_THROW(merge(tmp.file("all.sqlite"), {tmp.file("w.sqlite"), tmp.file("w2.sqlite")}), InputError);
    // Cores that share an edge do not overlap.
    write_region(tmp.file("e.sqlite"), Box{9.5, -90, 180, 90});
    EXPECT_NO_THROW(merge(tmp.file("ok.sqlite"), {tmp.file("w.sqlite"), tmp.file("e.sqlite")}));
}
