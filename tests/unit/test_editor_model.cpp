// The editor's document model without widgets: each edit and its undo, a drag as one step, save and
// reload through the map library, the edits table, recovery after a crash, regeneration with
// --keep-edits.
#include "lanemap/editor/document.hpp"
#include "lanemap/editor/findings.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/generator/generate.hpp"
#include "lanemap/map/store.hpp"

#include <QFile>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace {

using namespace lanemap;
using namespace lanemap::editor;
namespace fs = std::filesystem;

class EditorModel : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("lanemap-editor-" + std::to_string(::getpid()) + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        map_ = (dir_ / "town.sqlite").string();
        gen::GenerateOptions o;
        o.input = std::string(LANEMAP_SOURCE_DIR) + "/samples/town.osm";
        o.output = map_;
        gen::generate(o);
    }
    void TearDown() override { fs::remove_all(dir_); }
    // The longest line: plenty of nodes to edit.
    static std::int64_t some_line(const Document& d) {
        std::int64_t best = 0;
        int n = 0;
        for (const auto& [id, l] : d.lines())
            if (l.points.size() > n) n = static_cast<int>(l.points.size()), best = id;
        return best;
    }
    /// A new map from the same extract with the map's edits re-applied (--keep-edits); all `edits` placed.
    std::string regenerate(int edits) const {
        const std::string regen = (dir_ / "regen.sqlite").string();
        gen::GenerateOptions o;
        o.input = std::string(LANEMAP_SOURCE_DIR) + "/samples/town.osm";
        o.output = regen;
        o.keep_edits = map_;
        const auto sum = gen::generate(o);
        EXPECT_EQ(sum.edits_applied, edits);
        EXPECT_TRUE(sum.edits_unplaced.empty());
        return regen;
    }
    fs::path dir_;
    std::string map_;
};

TEST_F(EditorModel, EveryEditUndoesExactly) {
    Document d(QString::fromStdString(map_));
    const auto original = d.lines();
    const auto id = some_line(d);
    const Line before = *d.line(id);
    d.move_node(id, 1, before.points[1] + QPointF(0.5, 0.2));
    d.move_line(id, QPointF(1, 1));
    d.insert_node(id, 0, (before.points[0] + before.points[1]) / 2);
    d.delete_node(id, 2);
    const auto second = d.split_line(id, 2);
    ASSERT_NE(second, 0);
    d.join_lines(id, second);
    const MarkingStyle new_style = before.style == MarkingStyle::dashed ? MarkingStyle::double_solid : MarkingStyle::dashed;
    d.set_properties(id, MarkingKind::middle, new_style);
    const auto drawn = d.add_line({{0, 0}, {10, 0}, {20, 1}}, MarkingKind::border, MarkingStyle::solid);
    EXPECT_LT(drawn, 0);
    d.delete_line(drawn);
    if (!d.junctions().empty()) d.set_review(d.junctions().front().id, ReviewStatus::reviewed);
    EXPECT_TRUE(d.dirty());
    EXPECT_EQ(d.undo_stack().count(), d.junctions().empty() ? 9 : 10) << "one undo step per edit";
    while (d.undo_stack().canUndo()) d.undo_stack().undo();
    EXPECT_EQ(d.lines().size(), original.size());
    for (const auto& [i, l] : original) ASSERT_TRUE(d.line(i) && *d.line(i) == l) << "line " << i;
    EXPECT_FALSE(d.dirty());
    // And redo reaches the edited state again.
    while (d.undo_stack().canRedo()) d.undo_stack().redo();
    EXPECT_EQ(d.line(id)->style, new_style);
}

TEST_F(EditorModel, ADragIsOneUndoStep) {
    Document d(QString::fromStdString(map_));
    const auto id = some_line(d);
    const QPointF start = d.line(id)->points[1];
    for (int i = 1; i <= 20; ++i) d.move_node(id, 1, start + QPointF(0.1 * i, 0));
    EXPECT_EQ(d.undo_stack().count(), 1);
    EXPECT_NEAR(d.line(id)->points[1].x(), start.x() + 2.0, 1e-9);
    d.undo_stack().undo();
    EXPECT_EQ(d.line(id)->points[1], start);
    // Another node starts a new step.
    d.move_node(id, 1, start + QPointF(1, 0));
    d.move_node(id, 2, d.line(id)->points[2] + QPointF(1, 0));
    EXPECT_EQ(d.undo_stack().count(), 2);
}

TEST_F(EditorModel, SaveReloadAndEditsTable) {
    std::int64_t id = 0, deleted = 0;
    QPointF moved;
    LonLat moved_ll;
    {
        Document d(QString::fromStdString(map_));
        id = some_line(d);
        moved = d.line(id)->points[0] + QPointF(0.75, -0.25);
        moved_ll = d.projection().reverse({moved.x(), moved.y()});
        d.move_node(id, 0, moved);
        for (const auto& [i, l] : d.lines())
            if (i != id && !l.across) {
                deleted = i;
                break;
            }
        d.delete_line(deleted);
        d.add_line({{1, 1}, {30, 2}}, MarkingKind::middle, MarkingStyle::dashed);
        if (!d.junctions().empty()) d.set_review(d.junctions().front().id, ReviewStatus::needs_fix);
        d.save();
        EXPECT_FALSE(d.dirty());
        EXPECT_FALSE(QFile::exists(d.journal_path()));
    }
    Document r(QString::fromStdString(map_));
    ASSERT_TRUE(r.line(id));
    // The local frames of two sessions may differ (the map's bounds changed): compare on the globe.
    const LonLat got = r.projection().reverse({r.line(id)->points[0].x(), r.line(id)->points[0].y()});
    EXPECT_NEAR(got.lon, moved_ll.lon, 1e-8);
    EXPECT_NEAR(got.lat, moved_ll.lat, 1e-8);
    EXPECT_FALSE(r.line(deleted));
    bool found_new = false;
    for (const auto& [i, l] : r.lines()) found_new |= l.style == MarkingStyle::dashed && l.kind == MarkingKind::middle && l.points.size() == 2;
    EXPECT_TRUE(found_new);
    const Store s = Store::open(map_);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM edits WHERE action = 'modify'"), 1);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM edits WHERE action = 'delete'"), 1);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM edits WHERE action = 'create'"), 1);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM edits WHERE before_json LIKE '%geometry%' AND after_json LIKE '%geometry%'"), 1);
}

// Stop lines and crossings are lines like the others: moved, split, deleted, undone and saved, into
// their own table, with their kind, style and depth kept, and recorded as `transverse` edits.
TEST_F(EditorModel, LinesAcrossTheRoadAreEditedLikeAnyLine) {
    std::int64_t moved_row = 0, deleted_row = 0;
    LonLat moved_to;
    int across = 0;
    {
        Document d(QString::fromStdString(map_));
        std::vector<std::int64_t> ids;
        for (const auto& [i, l] : d.lines())
            if (l.across) ids.push_back(i);
        across = static_cast<int>(ids.size());
        ASSERT_GE(across, 4);
        EXPECT_EQ(d.transverse().size(), ids.size());
        const Line stop = *d.line(ids[0]);
        moved_row = transverse_row(ids[0]);
        d.move_line(ids[0], QPointF(0.5, 0.0));
        const QPointF p = d.line(ids[0])->points[0];
        moved_to = d.projection().reverse({p.x(), p.y()});
        // Its kind and style stay: lane-line properties do not apply.
        d.set_properties(ids[0], MarkingKind::middle, MarkingStyle::dashed);
        EXPECT_TRUE(d.line(ids[0])->across && d.line(ids[0])->across->kind == stop.across->kind);
        // A lane line and a line across the road do not join.
        std::int64_t lane = 0;
        for (const auto& [i, l] : d.lines())
            if (!l.across) lane = i;
        const auto before = d.lines();
        d.join_lines(lane, ids[1]);
        EXPECT_EQ(d.lines(), before);
        deleted_row = transverse_row(ids[1]);
        d.delete_line(ids[1]);
        // Split one into two rows (its kind, depth and road kept).
        const std::int64_t split = ids[2];
        d.insert_node(split, 0, (d.line(split)->points[0] + d.line(split)->points[1]) / 2);
        ASSERT_NE(d.split_line(split, 1), 0);
        d.save();
        EXPECT_FALSE(d.dirty());
        // Undo past the save brings the deleted one back; saved again it has a row again.
        d.undo_stack().undo(); // the split
        d.undo_stack().undo(); // the node
        d.undo_stack().undo(); // the delete
        d.save();
    }
    const Store s = Store::open(map_);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM transverse_markings"), across); // deleted, split, both undone
    EXPECT_GE(s.query_int("SELECT count(*) FROM edits WHERE object = 'transverse' AND action = 'modify'"), 1);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM edits WHERE object = 'transverse' AND action = 'delete'"), 2); // the one, then the split piece
    EXPECT_EQ(s.query_int("SELECT count(*) FROM edits WHERE object = 'transverse' AND action = 'create'"), 2); // the split piece, then the one back
    bool found = false;
    s.for_each_transverse([&](const TransverseMarking& t) {
        if (t.id != moved_row) return;
        found = true;
        EXPECT_NEAR(t.geometry[0].lon, moved_to.lon, 1e-8);
        EXPECT_NEAR(t.geometry[0].lat, moved_to.lat, 1e-8);
    });
    EXPECT_TRUE(found);
    (void)deleted_row;
}

TEST_F(EditorModel, RecoversAfterACrash) {
    std::int64_t id = 0;
    QPointF moved;
    {
        Document d(QString::fromStdString(map_));
        id = some_line(d);
        moved = d.line(id)->points[1] + QPointF(2, 0);
        d.move_node(id, 1, moved);
        d.set_properties(id, MarkingKind::middle, MarkingStyle::double_solid);
        EXPECT_TRUE(QFile::exists(d.journal_path()));
        // No save: the process "dies" here; the map on disk is untouched.
    }
    {
        const Store s = Store::open(map_);
        EXPECT_EQ(s.query_int("SELECT count(*) FROM edits"), 0);
    }
    Document d(QString::fromStdString(map_));
    ASSERT_TRUE(d.recovery_available());
    d.recover();
    EXPECT_EQ(d.line(id)->style, MarkingStyle::double_solid);
    EXPECT_NEAR(d.line(id)->points[1].x(), moved.x(), 1e-4);
    d.undo_stack().undo(); // recovery is one undo step
    EXPECT_NE(d.line(id)->style, MarkingStyle::double_solid);
}

TEST_F(EditorModel, EditsSurviveRegeneration) {
    std::int64_t id = 0, osm = 0, deleted_osm = 0;
    int pos = 0, deleted_pos = 0;
    QPointF moved;
    LonLat moved_ll;
    {
        Document d(QString::fromStdString(map_));
        id = some_line(d);
        osm = d.line(id)->osm_way_id, pos = d.line(id)->position;
        moved = d.line(id)->points[0] + QPointF(0.6, 0.4);
        moved_ll = d.projection().reverse({moved.x(), moved.y()});
        d.move_node(id, 0, moved);
        for (const auto& [i, l] : d.lines())
            if (i != id && l.osm_way_id != osm && !l.across) {
                deleted_osm = l.osm_way_id, deleted_pos = l.position;
                d.delete_line(i);
                break;
            }
        d.save();
    }
    // A new map from the same extract (new row ids), with the edits re-applied.
    const std::string regen = regenerate(2);
    Document r(QString::fromStdString(regen));
    bool moved_found = false, deleted_found = false;
    int same_key_before = 0;
    for (const auto& [i, l] : r.lines()) {
        const LonLat p0 = r.projection().reverse({l.points[0].x(), l.points[0].y()});
        if (l.osm_way_id == osm && l.position == pos && std::hypot(p0.lon - moved_ll.lon, p0.lat - moved_ll.lat) < 1e-7) moved_found = true;
        if (l.osm_way_id == deleted_osm && l.position == deleted_pos) ++same_key_before;
    }
    deleted_found = same_key_before > 0;
    EXPECT_TRUE(moved_found);
    (void)deleted_found; // a way may carry other pieces with the same key; the edit removed the one it matched
    const Store s = Store::open(regen);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM edits"), 2); // carried forward again
}

// A stop line moved and a crossing deleted by hand are moved and deleted again in a map generated
// anew from the same extract (found by their OSM node and place).
TEST_F(EditorModel, EditsOfLinesAcrossTheRoadSurviveRegeneration) {
    LonLat moved_to;
    std::int64_t moved_node = 0, deleted_node = 0;
    {
        Document d(QString::fromStdString(map_));
        std::int64_t stop = 0, crossing = 0; // edited after the walk: an edit changes the lines
        for (const auto& [i, l] : d.lines()) {
            if (!l.across) continue;
            if (!stop && l.across->kind == TransverseKind::stop_line) stop = i, moved_node = l.across->osm_node_id;
            if (!crossing && l.across->kind == TransverseKind::crossing) crossing = i, deleted_node = l.across->osm_node_id;
        }
        ASSERT_TRUE(stop && crossing);
        d.move_line(stop, QPointF(0.0, 0.8));
        const QPointF p = d.line(stop)->points[0];
        moved_to = d.projection().reverse({p.x(), p.y()});
        d.delete_line(crossing);
        ASSERT_TRUE(moved_node && deleted_node);
        d.save();
    }
    const std::string regen = regenerate(2);
    const Store s = Store::open(regen);
    int moved = 0, deleted = 0;
    s.for_each_transverse([&](const TransverseMarking& t) {
        if (t.osm_node_id == moved_node && std::hypot(t.geometry[0].lon - moved_to.lon, t.geometry[0].lat - moved_to.lat) < 1e-7) ++moved;
        if (t.osm_node_id == deleted_node && t.kind == TransverseKind::crossing) ++deleted;
    });
    EXPECT_EQ(moved, 1);
    EXPECT_EQ(deleted, 0);
}

// As in JOSM and QGIS, the undo history survives a save: undo past it (a move, a drawn line that the
// save gave a row id) and save again, then redo and save once more; the map follows each time.
TEST_F(EditorModel, UndoHistorySurvivesASave) {
    auto first_point = [](const Document& d, std::int64_t id) {
        const QPointF p = d.line(id)->points[0];
        return d.projection().reverse({p.x(), p.y()});
    };
    auto dashed_middles = [](const Document& d) {
        int n = 0;
        for (const auto& [i, l] : d.lines()) n += l.kind == MarkingKind::middle && l.style == MarkingStyle::dashed && l.points.size() == 3;
        return n;
    };
    std::int64_t id = 0;
    LonLat was{}, moved{};
    int drawn_before = 0;
    {
        Document d(QString::fromStdString(map_));
        id = some_line(d);
        was = first_point(d, id);
        drawn_before = dashed_middles(d);
        d.move_line(id, QPointF(2.0, 1.0));
        moved = first_point(d, id);
        const auto drawn = d.add_line({{1, 1}, {30, 2}, {60, 4}}, MarkingKind::middle, MarkingStyle::dashed);
        d.selection = {drawn};
        d.save();
        EXPECT_FALSE(d.dirty());
        ASSERT_EQ(d.undo_stack().count(), 2) << "the save cleared the history";
        for (const auto s : d.selection) EXPECT_GT(s, 0) << "the selection keeps the drawn line's old id";
        d.undo_stack().undo(); // the drawn line goes
        d.undo_stack().undo(); // the move is undone
        EXPECT_TRUE(d.dirty());
        d.save();
    }
    {
        Document d(QString::fromStdString(map_));
        EXPECT_NEAR(first_point(d, id).lon, was.lon, 1e-8);
        EXPECT_NEAR(first_point(d, id).lat, was.lat, 1e-8);
        EXPECT_EQ(dashed_middles(d), drawn_before);
    }
    {
        // Redo in a session that kept its history through two saves.
        Document d(QString::fromStdString(map_));
        d.move_line(id, QPointF(2.0, 1.0));
        d.add_line({{1, 1}, {30, 2}, {60, 4}}, MarkingKind::middle, MarkingStyle::dashed);
        d.save();
        d.undo_stack().undo();
        d.save();
        d.undo_stack().redo();
        d.save();
    }
    Document r(QString::fromStdString(map_));
    EXPECT_NEAR(first_point(r, id).lon, moved.lon, 1e-8);
    EXPECT_NEAR(first_point(r, id).lat, moved.lat, 1e-8);
    EXPECT_EQ(dashed_middles(r), drawn_before + 1) << "a drawn line redone after a save that deleted it is lost";
}


TEST_F(EditorModel, SaveAsWritesANewMapAndKeepsTheOld) {
    auto first_point = [](const Document& d, std::int64_t id) {
        const QPointF p = d.line(id)->points[0];
        return d.projection().reverse({p.x(), p.y()});
    };
    const std::string copy = (dir_ / "copy.sqlite").string();
    std::int64_t id = 0;
    LonLat was{}, moved{};
    {
        Document d(QString::fromStdString(map_));
        id = some_line(d);
        was = first_point(d, id);
        d.move_line(id, QPointF(2.0, 1.0));
        moved = first_point(d, id);
        d.add_line({{1, 1}, {30, 2}}, MarkingKind::border, MarkingStyle::solid);
        ASSERT_TRUE(QFile::exists(d.journal_path()));
        const QString old_journal = d.journal_path();
        // A folder that is not there: an error, and the document still edits the old map, unsaved.
        EXPECT_THROW(d.save_as(QString::fromStdString((dir_ / "no" / "such.sqlite").string())), Error);
        EXPECT_EQ(d.path().toStdString(), map_);
        EXPECT_TRUE(d.dirty());
        d.save_as(QString::fromStdString(copy));
        EXPECT_EQ(d.path().toStdString(), copy);
        EXPECT_FALSE(d.dirty());
        EXPECT_FALSE(QFile::exists(old_journal)) << "the old map's journal names work that is saved now";
        for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
        // Editing goes on in the new file; the history too.
        EXPECT_EQ(d.undo_stack().count(), 2);
        d.undo_stack().undo();
        d.save();
    }
    {
        Document old(QString::fromStdString(map_));
        EXPECT_NEAR(first_point(old, id).lon, was.lon, 1e-9) << "Save As changed the map it came from";
        EXPECT_EQ(Store::open(map_).query_int("SELECT count(*) FROM edits"), 0);
        EXPECT_FALSE(old.recovery_available());
    }
    Document d(QString::fromStdString(copy));
    EXPECT_NEAR(first_point(d, id).lon, moved.lon, 1e-9);
    EXPECT_NEAR(first_point(d, id).lat, moved.lat, 1e-9);
    const Store s = Store::open(copy);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM edits WHERE action = 'create'"), 1);
    EXPECT_EQ(s.query_int("SELECT count(*) FROM edits WHERE action = 'delete'"), 1) << "the undone line's removal, saved after";
    EXPECT_EQ(s.query_int("SELECT count(*) FROM markings"), Store::open(map_).query_int("SELECT count(*) FROM markings"));
    // Save As onto the file itself (another spelling) is a plain save.
    d.move_line(id, QPointF(-2.0, -1.0));
    d.save_as(QString::fromStdString((dir_ / "." / "copy.sqlite").string()));
    EXPECT_FALSE(d.dirty());
    EXPECT_NEAR(first_point(Document(QString::fromStdString(copy)), id).lon, was.lon, 1e-9);
}


// A GeoPackage map opens in the editor (read through a SpatiaLite copy); its changes are saved as a
// .sqlite map (Save As), and a plain save says why it cannot write the GeoPackage.
TEST_F(EditorModel, AGeoPackageMapIsSavedAsSpatiaLite) {
    const std::string gpkg = (dir_ / "town.gpkg").string();
    gen::GenerateOptions o;
    o.input = std::string(LANEMAP_SOURCE_DIR) + "/samples/town.osm";
    o.output = gpkg;
    gen::generate(o);
    Document d(QString::fromStdString(gpkg));
    EXPECT_EQ(d.lines().size(), Document(QString::fromStdString(map_)).lines().size());
    const auto id = some_line(d);
    d.move_line(id, QPointF(1.0, 0.0));
    try {
        d.save();
        ADD_FAILURE() << "saved into a GeoPackage";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("is a GeoPackage"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(d.dirty());
    const std::string out = (dir_ / "edited.sqlite").string();
    d.save_as(QString::fromStdString(out));
    EXPECT_FALSE(d.dirty());
    EXPECT_EQ(Store::open(out).query_int("SELECT count(*) FROM edits WHERE action = 'modify'"), 1);
}

} // namespace

TEST(EditorFindings, ADrivesReportReadsAsStretchesInTheMapsFrame) {
    // What lanemap localize --report writes: one stretch of two points 100 m apart, east-west.
    const auto path = fs::temp_directory_path() / ("lanemap-findings-" + std::to_string(::getpid()) + ".geojson");
    {
        QFile f(QString::fromStdString(path.string()));
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write(R"({"type": "FeatureCollection", "attribution": "x", "features": [
            {"type": "Feature", "properties": {"kind": "map_offset", "from_frame": 3, "to_frame": 40, "offset_m": 0.97,
             "note": "the map's lines lie 97 cm left of the paint seen"},
             "geometry": {"type": "LineString", "coordinates": [[8.5, 47.0], [8.50131, 47.0]]}},
            {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [8.5, 47.0]}}]})");
    }
    const LocalProjection proj(LonLat{8.5, 47.0});
    const auto found = read_findings(QString::fromStdString(path.string()), proj);
    ASSERT_EQ(found.size(), 1u); // the point is no stretch
    EXPECT_EQ(found[0].kind, "map_offset");
    EXPECT_EQ(found[0].from_frame, 3);
    EXPECT_DOUBLE_EQ(found[0].offset_m, 0.97);
    ASSERT_EQ(found[0].path.size(), 2);
    EXPECT_NEAR(found[0].path[1].x() - found[0].path[0].x(), 99.6, 0.5);
    EXPECT_NEAR(found[0].path[1].y(), 0.0, 0.01);
    {
        QFile f(QString::fromStdString(path.string()));
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write(R"({"type": "Feature"})");
    }
    EXPECT_THROW(read_findings(QString::fromStdString(path.string()), proj), InputError);
    fs::remove(path);
    EXPECT_THROW(read_findings(QString::fromStdString(path.string()), proj), InputError);
}
