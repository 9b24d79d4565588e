// The SpatiaLite store, on real files: create, migrate, write, read back, reject non-maps.
#include "lanemap/map/error.hpp"
#include "lanemap/map/store.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace lanemap;

namespace {
using test::TempDir;

Road sample_road() {
    Road r;
    r.osm_way_id = 42;
    r.highway = "primary";
    r.name = "Test";
    r.tags_json = R"({"highway":"primary"})";
    r.layout.lanes = {{LaneType::travel, Direction::backward, 3.5}, {LaneType::travel, Direction::forward, 3.5}};
    r.layout.markings = {{MarkingKind::border, MarkingStyle::solid, -3.5},
                         {MarkingKind::middle, MarkingStyle::dashed, 0},
                         {MarkingKind::border, MarkingStyle::solid, 3.5}};
    r.layout.width = 7;
    r.layout.forward = r.layout.backward = 1;
    r.geometry = {{9.5, 47.1}, {9.501, 47.1005}};
    return r;
}

// A line along the road, at the given position across it.
Marking line_on(const Road& r, int position) {
    Marking m;
    m.road_id = r.id;
    m.osm_way_id = r.osm_way_id;
    m.position = position;
    m.geometry = r.geometry;
    return m;
}
} // namespace

TEST(Store, CreateWriteReadBack) {
    TempDir tmp("test");
    const auto path = tmp.file("map.sqlite");
    {
        Store s = Store::create(path);
        EXPECT_EQ(s.schema_version(), latest_schema_version());
        Transaction tx(s);
        Road r = sample_road();
        s.insert_road(r);
        Marking m = line_on(r, 1);
        m.kind = MarkingKind::middle;
        m.style = MarkingStyle::dashed;
        s.insert_marking(m);
        s.set_meta("driving_side", "right");
        tx.commit();
    }
    const Store s = Store::open(path);
    EXPECT_EQ(s.meta("driving_side"), "right");
    EXPECT_EQ(s.meta("schema_version"), std::to_string(latest_schema_version()));
    const auto c = s.counts();
    EXPECT_EQ(c.roads, 1);
    EXPECT_EQ(c.markings, 1);
    int n = 0;
    s.for_each_road([&](const Road& r) {
        ++n;
        EXPECT_EQ(r.osm_way_id, 42);
        EXPECT_EQ(r.layout.lanes.size(), 2u);
        EXPECT_EQ(r.layout.markings[1].style, MarkingStyle::dashed);
        ASSERT_EQ(r.geometry.size(), 2u);
        EXPECT_DOUBLE_EQ(r.geometry[1].lon, 9.501);
    });
    EXPECT_EQ(n, 1);
    // Real SpatiaLite geometry with a working spatial index.
    EXPECT_EQ(s.query_int("SELECT count(*) FROM markings WHERE ST_IsValid(geom) AND ST_SRID(geom) = 4326"), 1);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM markings WHERE ROWID IN (SELECT ROWID FROM SpatialIndex "
                          "WHERE f_table_name = 'markings' AND search_frame = BuildMbr(9.49, 47.09, 9.51, 47.11))"),
              1);
    const auto b = s.bounds();
    EXPECT_TRUE(b.valid());
    EXPECT_DOUBLE_EQ(b.min_lon, 9.5);
}

TEST(Store, PaintColourAndWidthRoundTrip) {
    // A yellow line of 0.25 m comes back as it went in, an update keeps it, and the schema refuses an
    // unknown colour and a width outside (0, 1] m.
    TempDir tmp("test");
    const auto path = tmp.file("map.sqlite");
    {
        Store s = Store::create(path);
        Transaction tx(s);
        Road r = sample_road();
        s.insert_road(r);
        Marking m = line_on(r, 0);
        m.colour = PaintColour::yellow, m.width = 0.25;
        s.insert_marking(m);
        Marking plain = line_on(r, 1); // white, the default width
        s.insert_marking(plain);
        tx.commit();
    }
    Store s = Store::open(path, Store::Mode::read_write);
    std::vector<Marking> back;
    s.for_each_marking([&](const Marking& m) { back.push_back(m); });
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[0].colour, PaintColour::yellow);
    EXPECT_DOUBLE_EQ(back[0].width, 0.25);
    EXPECT_EQ(back[1].colour, PaintColour::white);
    EXPECT_DOUBLE_EQ(back[1].width, kDefaultLineWidth);
    // Updating a line's geometry keeps its paint.
    back[0].geometry.back().lon += 1e-5;
    s.update_marking(back[0]);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM markings WHERE colour = 'yellow' AND width_m = 0.25"), 1);
    char* err = nullptr;
    EXPECT_NE(sqlite3_exec(s.handle(), "UPDATE markings SET width_m = 0 WHERE id = 1", nullptr, nullptr, &err), SQLITE_OK);
    sqlite3_free(err);
    EXPECT_NE(sqlite3_exec(s.handle(), "UPDATE markings SET colour = 'red' WHERE id = 1", nullptr, nullptr, &err), SQLITE_OK);
    sqlite3_free(err);
}

TEST(Store, RollbackLeavesNothing) {
    TempDir tmp("test");
    const auto path = tmp.file("map.sqlite");
    Store s = Store::create(path);
    {
        Transaction tx(s);
        Road r = sample_road();
        s.insert_road(r);
    }
    EXPECT_EQ(s.counts().roads, 0);
}

TEST(Store, RejectsBadMarkingValues) {
    TempDir tmp("test");
    Store s = Store::create(tmp.file("map.sqlite"));
    char* err = nullptr;
    const int rc = sqlite3_exec(s.handle(), "INSERT INTO markings(road_id, osm_way_id, marking, style, position, offset_m) "
                                            "VALUES (1, 1, 'centre', 'solid', 0, 0)", nullptr, nullptr, &err);
    sqlite3_free(err);
    EXPECT_NE(rc, SQLITE_OK);
}

TEST(Store, CreateRefusesExistingFile) {
    TempDir tmp("test");
    const auto path = tmp.file("map.sqlite");
    Store::create(path);
    EXPECT_THROW(Store::create(path), InputError);
}

TEST(Store, OpenRejectsNonMaps) {
    TempDir tmp("test");
    EXPECT_THROW(Store::open(tmp.file("missing.sqlite")), InputError);
    const auto text = tmp.file("text.sqlite");
    std::ofstream(text) << "this is not a database\n";
    EXPECT_THROW(Store::open(text), InputError);
    const auto plain = tmp.file("plain.sqlite");
    sqlite3* db = nullptr;
    sqlite3_open(plain.c_str(), &db);
    sqlite3_exec(db, "CREATE TABLE t(x)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
    EXPECT_THROW(Store::open(plain), InputError);
}

TEST(Store, RejectsNewerSchema) {
    TempDir tmp("test");
    const auto path = tmp.file("map.sqlite");
    { Store::create(path); }
    sqlite3* db = nullptr;
    sqlite3_open(path.c_str(), &db);
    sqlite3_exec(db, "PRAGMA user_version = 999", nullptr, nullptr, nullptr);
    sqlite3_close(db);
    EXPECT_THROW(Store::open(path), InputError);
}

// A GeoPackage's user_version (10200 and up) is its own, not a newer lanemap schema: the error says
// what the file is.
TEST(Store, AGeoPackageIsNotANewerMap) {
    TempDir tmp("test");
    const auto path = tmp.file("other.gpkg");
    sqlite3* db = nullptr;
    sqlite3_open(path.c_str(), &db);
    sqlite3_exec(db, "PRAGMA application_id = 1196444487; PRAGMA user_version = 10200; CREATE TABLE gpkg_contents (table_name TEXT)", nullptr, nullptr, nullptr);
    sqlite3_close(db);
    try {
        Store::open(path);
        ADD_FAILURE() << "opened";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("not a lanemap map (a GeoPackage without lanemap's meta)"), std::string::npos) << e.what();
    }
}

// Bulk mode skips the schema's CHECKs on its own connection only (the values it binds come from the
// store's enums): the map, opened again, refuses a line style the schema does not name.
TEST(Store, BulkModeLeavesTheMapsChecksInForce) {
    TempDir tmp("test");
    const auto path = tmp.file("map.sqlite");
    {
        Store s = Store::create(path);
        s.set_bulk_mode();
        Transaction tx(s);
        s.suspend_spatial_indexes();
        Road r = sample_road();
        s.insert_road(r);
        s.restore_spatial_indexes();
        tx.commit();
    }
    Store s = Store::open(path, Store::Mode::read_write);
    try {
        s.query_int("INSERT INTO markings (road_id, osm_way_id, marking, style, position, offset_m, geom) "
                    "SELECT id, osm_way_id, 'border', 'wiggly', 0, 0, geom FROM roads LIMIT 1 RETURNING id");
        ADD_FAILURE() << "a style the schema does not name was stored";
    } catch (const DatabaseError& e) {
        EXPECT_NE(std::string(e.what()).find("CHECK constraint failed"), std::string::npos) << e.what();
    }
}

TEST(Store, JunctionsRoundTripAsRealPolygons) {
    TempDir tmp("test");
    const auto path = tmp.file("map.sqlite");
    {
        Store s = Store::create(path);
        Transaction tx(s);
        s.suspend_spatial_indexes(); // the bulk path the generator takes
        Junction j;
        j.osm_node_ids = {7, 9000000000};
        j.degree = 4;
        j.kind = JunctionKind::crossroads;
        j.complexity = 5.5;
        j.polygon = {{9.5, 47.1}, {9.501, 47.1}, {9.501, 47.101}, {9.5, 47.101}, {9.5, 47.1}};
        s.insert_junction(j);
        Road r = sample_road();
        s.insert_road(r);
        s.restore_spatial_indexes();
        tx.commit();
    }
    const Store s = Store::open(path);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM junctions WHERE ST_IsValid(geom) AND GeometryType(geom) = 'POLYGON'"), 1);
    EXPECT_NEAR(static_cast<double>(s.query_int("SELECT ST_Area(geom, 1) FROM junctions")), 111.0 * 75.8, 200.0);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM roads WHERE ST_IsValid(geom) AND GeometryType(geom) = 'LINESTRING'"), 1);
    // Indexes and SpatiaLite's triggers are back after the bulk load.
    EXPECT_EQ(s.query_int("SELECT count(*) FROM idx_junctions_geom"), 1);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM idx_roads_geom"), 1);
    EXPECT_GT(s.query_int("SELECT count(*) FROM sqlite_master WHERE type = 'trigger' AND tbl_name = 'markings'"), 3);
    int n = 0;
    s.for_each_junction([&](const Junction& j) {
        ++n;
        EXPECT_EQ(j.osm_node_ids, (std::vector<std::int64_t>{7, 9000000000}));
        EXPECT_EQ(j.kind, JunctionKind::crossroads);
        EXPECT_EQ(j.review_status, ReviewStatus::unreviewed);
        EXPECT_EQ(j.polygon.size(), 5u);
    });
    EXPECT_EQ(n, 1);
}

// The lines' topology: a marking's successors are the markings starting where it ends (within a
// centimetre), rebuilt from the geometry, gone with a deleted line, and filled in for an older map on
// its first writable open.
TEST(Store, SuccessorsFromTheGeometry) {
    TempDir tmp("test");
    const auto path = tmp.file("map.sqlite");
    const double m_lon = 1 / (111320.0 * std::cos(47.1 * 3.14159265358979 / 180)); // degrees of longitude a metre
    std::int64_t a = 0, b = 0, c = 0, d = 0;
    {
        Store s = Store::create(path);
        Transaction tx(s);
        Road r = sample_road();
        s.insert_road(r);
        auto line = [&](std::vector<LonLat> g) {
            Marking m = line_on(r, 0);
            m.geometry = std::move(g);
            return s.insert_marking(m);
        };
        a = line({{9.5, 47.1}, {9.501, 47.1}});
        b = line({{9.501 + 0.003 * m_lon, 47.1}, {9.502, 47.1}});  // 3 mm on: runs on
        c = line({{9.501 + 0.05 * m_lon, 47.1}, {9.502, 47.101}}); // 5 cm off: a gap, not a successor
        d = line({{9.502, 47.1}, {9.503, 47.1}});                   // after b
        EXPECT_EQ(s.rebuild_successors(), 2);
        tx.commit();
        EXPECT_EQ(s.successors(), (std::vector<std::pair<std::int64_t, std::int64_t>>{{a, b}, {b, d}}));
        EXPECT_THROW(s.rebuild_successors(0), DatabaseError);
        s.delete_marking(b);
        EXPECT_EQ(s.successors(), (std::vector<std::pair<std::int64_t, std::int64_t>>{})) << "a deleted line's links stay";
        EXPECT_EQ(s.rebuild_successors(), 0);
        b = line({{9.501, 47.1}, {9.502, 47.1}});
        EXPECT_EQ(s.rebuild_successors(), 2);
    }
    (void)c;
    // A map of schema 4 (no topology table): read-only it has no successors; its first writable open
    // migrates it and fills them in.
    {
        // The later geometry table through SpatiaLite (its metadata and index with it).
        Store w = Store::open(path, Store::Mode::read_write);
        ASSERT_EQ(w.query_int("SELECT DropTable(NULL, 'transverse_markings')"), 1);
        ASSERT_EQ(w.query_int("SELECT DropTable(NULL, 'surface_symbols')"), 1);
    }
    sqlite3* db = nullptr;
    sqlite3_open(path.c_str(), &db);
    sqlite3_exec(db, "DROP TABLE marking_successors; DROP TABLE layer_styles; ALTER TABLE markings DROP COLUMN colour; ALTER TABLE markings DROP COLUMN width_m; PRAGMA user_version = 4", nullptr, nullptr, nullptr);
    sqlite3_close(db);
    EXPECT_TRUE(Store::open(path).successors().empty());
    { Store::open(path, Store::Mode::read_write); }
    const Store s = Store::open(path);
    EXPECT_EQ(s.schema_version(), latest_schema_version());
    EXPECT_EQ(s.successors(), (std::vector<std::pair<std::int64_t, std::int64_t>>{{a, b}, {b, d}}));
}
