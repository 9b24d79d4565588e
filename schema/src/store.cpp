#include "lanemap/map/store.hpp"
#include "lanemap/map/transverse_lines.hpp"

#include "lanemap/map/error.hpp"
#include "lanemap/map/geopackage.hpp"
#include "lanemap/map/grid_cells.hpp"
#include "lanemap/map/layer_styles.hpp"
#include "lanemap/map/layout_json.hpp"
#include "lanemap/map/output_guard.hpp"
#include "empty_map_template.hpp"
#include "migrations.hpp"
#include "rtree_bulk.hpp"
#include "sqlite_failure.hpp"
#include "stmt.hpp"
#include "wkb.hpp"
#include "lanemap/map/geometry.hpp"
#include "lanemap/map/projection.hpp"
#include "lanemap/map/tiles.hpp"

#include "spatialite_api.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>
#include <unistd.h>
#include <utility>

namespace lanemap {
using detail::exec;
using detail::Stmt;

int latest_schema_version() { return detail::kMigrations.empty() ? 0 : detail::kMigrations.back().version; }
const char* library_version() { return LANEMAP_VERSION; }

struct Store::Impl {
    sqlite3* db = nullptr;
    void* splite_cache = nullptr;
    std::string path;
    Stmt insert_road;
    Stmt insert_marking;
    Stmt insert_junction;
    Stmt insert_transverse;
    Stmt insert_symbol;
    Stmt near;
    Stmt near_across;
    std::vector<std::pair<std::string, std::string>> suspended_triggers; ///< name, CREATE statement
    std::map<std::string, std::vector<detail::RtreeBox>> index_pending; ///< per spatial table, while bulk
    bool bulk = false;

    /// During a bulk load: the row's box, for the table's R*Tree when the load ends.
    void index_row(const char* table, std::int64_t id, const std::vector<LonLat>& g) {
        if (!bulk || g.empty()) return;
        double x0 = g[0].lon, x1 = x0, y0 = g[0].lat, y1 = y0;
        for (const auto& p : g) {
            x0 = std::min(x0, p.lon), x1 = std::max(x1, p.lon);
            y0 = std::min(y0, p.lat), y1 = std::max(y1, p.lat);
        }
        index_pending.at(table).push_back({id, x0, x1, y0, y1});
    }

    ~Impl() {
        insert_road = Stmt{};
        insert_marking = Stmt{};
        insert_junction = Stmt{};
        insert_transverse = Stmt{};
        insert_symbol = Stmt{};
        near = Stmt{};
        near_across = Stmt{};
        if (db) sqlite3_close_v2(db);
        if (splite_cache) detail::spatialite().cleanup_ex(splite_cache);
        if (!owned_temp.empty()) {
            std::error_code ec;
            std::filesystem::remove(owned_temp, ec);
        }
    }
    /// A temporary SpatiaLite copy this store reads (a GeoPackage map's), removed with the store.
    std::string owned_temp;

    void open(const std::string& p, int flags) {
        path = p;
        if (sqlite3_open_v2(p.c_str(), &db, flags, nullptr) != SQLITE_OK) {
            std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
            throw InputError("cannot open database '" + p + "': " + msg);
        }
        sqlite3_extended_result_codes(db, 1);
        // Another program's write lock: wait up to 2 s, then say so (not "not an SQLite database").
        sqlite3_busy_timeout(db, 2000);
        const auto& sl = detail::spatialite();
        splite_cache = sl.alloc_connection();
        sl.init_ex(db, splite_cache, 0);
        exec(db, "PRAGMA foreign_keys = ON", "pragma");
    }

    /// SpatiaLite's metadata with only the WGS84 reference systems. SpatiaLite prints its own
    /// failures to stderr (several lines on a full disk) whatever the verbosity, so stderr is held
    /// back for the call and the failure becomes one error here.
    /// `own_transaction`: SpatiaLite wraps it in a transaction of its own (else the caller's holds it).
    void init_spatial_metadata(bool own_transaction) {
        static std::mutex stderr_mutex;
        std::int64_t ok = 0;
        {
            const std::lock_guard<std::mutex> lock(stderr_mutex);
            std::fflush(stderr);
            const int saved = ::dup(2), null = ::open("/dev/null", O_WRONLY);
            if (saved >= 0 && null >= 0) ::dup2(null, 2);
            try {
                Stmt init(db, own_transaction ? "SELECT InitSpatialMetadata(1, 'WGS84')" : "SELECT InitSpatialMetadata(0, 'WGS84')");
                init.step();
                ok = init.col_int(0);
            } catch (...) {
                ok = 0;
            }
            std::fflush(stderr);
            if (saved >= 0 && null >= 0) ::dup2(saved, 2);
            if (saved >= 0) ::close(saved);
            if (null >= 0) ::close(null);
        }
        if (ok) return;
        const std::string dir = std::filesystem::path(path).parent_path().string();
        if ((sqlite3_errcode(db) & 0xff) == SQLITE_FULL || disk_full(dir)) {
            throw DatabaseError("no space left on the disk of '" + (dir.empty() ? std::string(".") : dir) +
                                "' (No space left on device)");
        }
        throw DatabaseError(detail::sqlite_failure(db, "cannot create the SpatiaLite metadata"));
    }

    int user_version() const {
        Stmt s(db, "PRAGMA user_version");
        s.step();
        return static_cast<int>(s.col_int(0));
    }

    /// Brings the file to the latest schema, a transaction a migration; `in_transaction`: the caller's
    /// transaction holds them all (a new map).
    void migrate(bool in_transaction = false) {
        int version = user_version();
        if (version == 0) {
            // A fresh file: SpatiaLite's metadata with only the WGS84 reference systems (fast; the full
            // EPSG table adds seconds and megabytes we do not use).
            Stmt check(db, "SELECT CheckSpatialMetaData()");
            check.step();
            if (check.col_int(0) == 0) init_spatial_metadata(!in_transaction);
        }
        for (const auto& m : detail::kMigrations) {
            if (m.version <= version) continue;
            if (!in_transaction) exec(db, "BEGIN", "begin migration");
            try {
                exec(db, m.sql, std::string("migration ") + m.name);
                exec(db, "PRAGMA user_version = " + std::to_string(m.version), "set version");
                exec(db,
                     "INSERT OR REPLACE INTO meta(key, value) VALUES ('schema_version', '" +
                         std::to_string(m.version) + "')",
                     "record version");
                if (!in_transaction) exec(db, "COMMIT", "commit migration");
            } catch (...) {
                if (!in_transaction) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
                throw;
            }
            version = m.version;
        }
    }

    void check_is_map() const {
        Stmt s(db, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name IN ('meta','roads','markings')");
        s.step();
        if (s.col_int(0) != 3) throw InputError("'" + path + "' is not a lanemap map (" + what_it_is() + ")");
    }

    /// What a database that is not a lanemap map is, for the error: a SpatiaLite file or some other
    /// SQLite (a GeoPackage never gets here: Store::open reads those through read_geopackage).
    std::string what_it_is() const {
        Stmt t(db, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name = 'geometry_columns'");
        t.step();
        return t.col_int(0) > 0 ? "a SpatiaLite database without lanemap's meta/roads/markings tables" : "no meta/roads/markings tables";
    }
    /// Whether the database has lanemap's meta table with a schema version (a map of lanemap's).
    bool has_lanemap_meta() const {
        Stmt t(db, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name = 'meta'");
        t.step();
        if (t.col_int(0) == 0) return false;
        Stmt m(db, "SELECT count(*) FROM meta WHERE key = 'schema_version'");
        return m.step() && m.col_int(0) > 0;
    }
};

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

Store Store::create(const std::string& path) {
    if (std::filesystem::exists(path)) throw InputError("'" + path + "' already exists");
    // The empty map made at build time, where this program carries it (src/empty_map_template.hpp):
    // written out, checked, and dated now (SpatiaLite's history, with this run's versions, and the
    // layer styles), so that it holds what one made from scratch here would.
    if (detail::write_empty_map_template(path, latest_schema_version())) {
        auto impl = std::make_unique<Impl>();
        try {
            impl->open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX);
            Stmt check(impl->db, "SELECT CheckSpatialMetaData()");
            check.step();
            if (impl->user_version() == latest_schema_version() && check.col_int(0) == 3) {
                exec(impl->db,
                     "BEGIN; UPDATE spatialite_history SET timestamp = strftime('%Y-%m-%dT%H:%M:%fZ', 'now'), "
                     "ver_sqlite = sqlite_version(), ver_splite = spatialite_version(); "
                     "UPDATE layer_styles SET update_time = CURRENT_TIMESTAMP; COMMIT",
                     "date the empty map");
                return Store(std::move(impl));
            }
        } catch (const Error&) {
            // from scratch below, which says what is wrong in its own words
        }
        impl.reset();
        std::error_code ec;
        std::filesystem::remove(path, ec);
    }
    auto impl = std::make_unique<Impl>();
    impl->open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX);
    // The empty map in one transaction: SpatiaLite's metadata, every migration and the layer styles
    // land together or not at all, with one commit's syncs instead of a commit each (a sixth of the
    // time generate spent on Liechtenstein, on the core the reader decodes on).
    exec(impl->db, "BEGIN", "begin the empty map");
    try {
        impl->migrate(true);
        Store store(std::move(impl));
        write_default_layer_styles(store);
        store.commit();
        return store;
    } catch (...) {
        if (impl) sqlite3_exec(impl->db, "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
    }
}

namespace {
/// A write that was killed (the editor's save, a generate into its own map) leaves a hot rollback
/// journal beside the map. A read-only connection cannot roll it back and SQLite then refuses the map
/// ("not a database", SQLITE_READONLY_ROLLBACK) until something opens it for writing: do that first,
/// briefly, where the folder can be written. Reading takes a shared lock, which rolls a hot journal back;
/// a journal that belongs to a write still in progress is not hot and is left alone.
void roll_back_hot_journal(const std::string& path) {
    std::error_code ec;
    const std::string journal = path + "-journal";
    if (!std::filesystem::exists(journal, ec) || std::filesystem::file_size(journal, ec) == 0) return;
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr) == SQLITE_OK) {
        sqlite3_busy_timeout(db, 2000);
        sqlite3_exec(db, "PRAGMA user_version", nullptr, nullptr, nullptr);
    }
    sqlite3_close_v2(db); // the read-only open below reports whatever is still wrong
}
} // namespace

Store Store::open(const std::string& path, Mode mode) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError("'" + path + "' does not exist");
    if (std::filesystem::is_directory(path, ec)) throw InputError("'" + path + "' is a directory, not a map");
    if (is_geopackage(path)) {
        // A GeoPackage map is read through a temporary SpatiaLite copy; lanemap changes maps in SpatiaLite.
        if (mode == Mode::read_write)
            throw InputError("'" + path + "' is a GeoPackage: lanemap changes maps in SpatiaLite (save it as a .sqlite map first, e.g. lanemap-editor's Save As)");
        static std::atomic<int> serial{0};
        const std::string tmp = (std::filesystem::temp_directory_path() /
                                 ("lanemap-gpkg-" + std::to_string(::getpid()) + "-" + std::to_string(serial++) + ".sqlite")).string();
        std::filesystem::remove(tmp, ec);
        try {
            read_geopackage(path, tmp);
        } catch (...) {
            std::filesystem::remove(tmp, ec);
            throw;
        }
        Store store = open(tmp, Mode::read_only);
        store.impl_->owned_temp = tmp;
        return store;
    }
    if (mode == Mode::read_only) roll_back_hot_journal(path);
    auto impl = std::make_unique<Impl>();
    impl->open(path, (mode == Mode::read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE) | SQLITE_OPEN_NOMUTEX);
    int version = 0;
    try {
        version = impl->user_version();
    } catch (const DatabaseError& e) {
        const int code = sqlite3_errcode(impl->db);
        if (code == SQLITE_BUSY || code == SQLITE_LOCKED || std::string(e.what()).find("locked") != std::string::npos)
            throw InputError("'" + path + "' is locked by another program (a write in progress); try again when it is done");
        if (sqlite3_extended_errcode(impl->db) == SQLITE_READONLY_ROLLBACK)
            throw InputError("'" + path + "' has an unfinished write (a program was stopped while saving it) that "
                             "only a writable open can undo, and its folder cannot be written");
        throw InputError("'" + path + "' is not an SQLite database");
    }
    // A user_version another program set (without lanemap's meta) is not a newer lanemap.
    if (version > latest_schema_version() && !impl->has_lanemap_meta()) throw InputError("'" + path + "' is not a lanemap map (" + impl->what_it_is() + ")");
    if (version > latest_schema_version()) {
        throw InputError("'" + path + "' has schema version " + std::to_string(version) +
                         ", newer than this lanemap knows (" + std::to_string(latest_schema_version()) + ")");
    }
    if (version == 0) throw InputError("'" + path + "' is not a lanemap map (" + (impl->has_lanemap_meta() ? std::string("schema version 0") : impl->what_it_is()) + ")");
    if (mode == Mode::read_write) impl->migrate();
    impl->check_is_map();
    Store store(std::move(impl));
    // A map from before the topology table gets it filled on its first writable open, and one from
    // before the QGIS styles gets them.
    if (mode == Mode::read_write && version < 6) {
        Transaction tx(store);
        if (version < 5) store.rebuild_successors();
        write_default_layer_styles(store);
        tx.commit();
    } else if (mode == Mode::read_write &&
               store.query_int("SELECT count(*) FROM layer_styles WHERE f_table_name = 'surface_symbols' AND styleName = 'lanemap'") == 0) {
        // A map from before the styles of the paint across the road and the symbols gets them.
        Transaction tx(store);
        write_default_layer_styles(store);
        tx.commit();
    }
    return store;
}

int Store::schema_version() const { return impl_->user_version(); }

void Store::set_bulk_mode() {
    // A 100 MB page cache: 200 MB was no faster on 64 copies of Liechtenstein (farm-bench: 1.015x)
    // and held 70 MB more at the peak.
    // The schema's CHECKs (a style among six names, a position >= 0) test values the store binds from
    // its own enums and counts, or copies from maps that passed them: in bulk they only cost (SQLite
    // builds a table of an IN list's values for every row).
    exec(impl_->db, "PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF; PRAGMA cache_size = -100000; PRAGMA ignore_check_constraints = ON",
         "bulk pragmas");
}

namespace {
struct SpatialTable {
    const char* name;
};
constexpr SpatialTable kSpatialTables[] = {{"roads"}, {"markings"}, {"junctions"}, {"transverse_markings"}, {"surface_symbols"}};
}

void Store::suspend_spatial_indexes() {
    // SpatiaLite's per-row triggers (the R*Tree update, geometry type checks, and an UPDATE of
    // geometry_columns_time on every insert) prepare and run SQL for each row. During a bulk load the
    // inserts keep their rows' boxes and the R*Trees are filled once at the end (packed, where empty:
    // rtree_bulk.hpp); the triggers come back as they were afterwards.
    Stmt q(impl_->db, "SELECT name, sql FROM sqlite_master WHERE type = 'trigger' AND tbl_name IN "
                      "('roads', 'markings', 'junctions', 'transverse_markings', 'surface_symbols')");
    while (q.step()) impl_->suspended_triggers.emplace_back(q.col_text(0), q.col_text(1));
    for (const auto& [name, sql] : impl_->suspended_triggers) {
        exec(impl_->db, "DROP TRIGGER \"" + name + "\"", "suspend trigger");
    }
    for (const auto& t : kSpatialTables) impl_->index_pending[t.name].clear();
    impl_->bulk = true;
}

void Store::index_copied_rows() {
    if (!impl_->bulk) throw DatabaseError("index_copied_rows outside a bulk load (suspend_spatial_indexes first)");
    for (const auto& t : kSpatialTables) {
        Stmt q(impl_->db, std::string("SELECT id, MbrMinX(geom), MbrMaxX(geom), MbrMinY(geom), MbrMaxY(geom) FROM ") + t.name + " WHERE MbrMinX(geom) IS NOT NULL ORDER BY id");
        auto& pending = impl_->index_pending.at(t.name);
        while (q.step()) pending.push_back({q.col_int(0), q.col_double(1), q.col_double(2), q.col_double(3), q.col_double(4)});
    }
}

void Store::restore_spatial_indexes() {
    for (auto& [table, boxes] : impl_->index_pending) detail::rtree_fill(impl_->db, "idx_" + table + "_geom", std::move(boxes));
    impl_->index_pending.clear();
    for (const auto& [name, sql] : impl_->suspended_triggers) exec(impl_->db, sql, "restore trigger " + name);
    impl_->suspended_triggers.clear();
    impl_->bulk = false;
}

void Store::begin() { exec(impl_->db, "BEGIN", "begin"); }
void Store::commit() { exec(impl_->db, "COMMIT", "commit"); }
void Store::rollback() { exec(impl_->db, "ROLLBACK", "rollback"); }

void Store::copy_to(const std::string& path) const {
    Stmt s(impl_->db, "VACUUM INTO ?");
    s.bind(1, path).run();
}

void Store::set_default_layer_style(const std::string& table, const std::string& column, const std::string& qml, const std::string& description) {
    Stmt del(impl_->db, "DELETE FROM layer_styles WHERE f_table_name = ? AND styleName = 'lanemap'");
    del.bind(1, table).run();
    // Other default styles of the table (a user's) give way: QGIS applies the default one.
    Stmt un(impl_->db, "UPDATE layer_styles SET useAsDefault = 0 WHERE f_table_name = ?");
    un.bind(1, table).run();
    // QGIS's SpatiaLite provider looks a layer's styles up by f_table_schema IS NULL (no schemas in a
    // SpatiaLite file).
    Stmt s(impl_->db, "INSERT INTO layer_styles (f_table_catalog, f_table_schema, f_table_name, f_geometry_column, styleName, styleQML, styleSLD, "
                      "useAsDefault, description, owner, ui) VALUES (NULL, NULL, ?, ?, 'lanemap', ?, '', 1, ?, 'lanemap', '')");
    s.bind(1, table).bind(2, column).bind(3, qml).bind(4, description).run();
}

void Store::set_meta(const std::string& key, const std::string& value) {
    Stmt s(impl_->db, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
    s.bind(1, key).bind(2, value).run();
}

std::optional<std::string> Store::meta(const std::string& key) const {
    Stmt s(impl_->db, "SELECT value FROM meta WHERE key = ?");
    s.bind(1, key);
    if (s.step()) return s.col_text(0);
    return std::nullopt;
}

std::map<std::string, std::string> Store::all_meta() const {
    std::map<std::string, std::string> out;
    Stmt s(impl_->db, "SELECT key, value FROM meta ORDER BY key");
    while (s.step()) out[s.col_text(0)] = s.col_text(1);
    return out;
}

std::int64_t Store::insert_road(Road& road) {
    auto& s = impl_->insert_road;
    if (!s.prepared()) {
        s = Stmt(impl_->db,
                 "INSERT INTO roads (osm_way_id, highway, name, oneway, lanes_forward, lanes_backward, "
                 "lanes_both_ways, lane_count, width, centre_offset, placement, layout, tags, from_node, to_node, "
                 "junction_id, geom) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    }
    const auto& l = road.layout;
    s.bind(1, road.osm_way_id).bind(2, road.highway);
    if (road.name.empty()) s.bind_null(3);
    else s.bind(3, road.name);
    s.bind(4, l.oneway).bind(5, l.forward).bind(6, l.backward).bind(7, l.both_ways);
    s.bind(8, static_cast<int>(l.lanes.size())).bind(9, l.width).bind(10, l.centre_offset);
    if (l.placement.empty()) s.bind_null(11);
    else s.bind(11, l.placement);
    s.bind(12, road.layout_json.empty() ? layout_to_json(l) : road.layout_json).bind(13, road.tags_json.empty() ? std::string("{}") : road.tags_json);
    s.bind(14, road.from_node).bind(15, road.to_node);
    if (road.junction_id) s.bind(16, road.junction_id);
    else s.bind_null(16);
    s.bind_blob(17, detail::spatialite_linestring(road.geometry, 4326));
    s.run();
    road.id = sqlite3_last_insert_rowid(impl_->db);
    impl_->index_row("roads", road.id, road.geometry);
    return road.id;
}

std::int64_t Store::insert_marking(Marking& m) {
    auto& s = impl_->insert_marking;
    if (!s.prepared()) {
        s = Stmt(impl_->db,
                 "INSERT INTO markings (road_id, osm_way_id, marking, style, position, offset_m, geom, colour, width_m) "
                 "VALUES (?,?,?,?,?,?,?,?,?)");
    }
    s.bind(1, m.road_id).bind(2, m.osm_way_id).bind(3, std::string(to_string(m.kind)));
    s.bind(4, std::string(to_string(m.style))).bind(5, m.position).bind(6, m.offset);
    s.bind_blob(7, detail::spatialite_linestring(m.geometry, 4326));
    s.bind(8, std::string(to_string(m.colour))).bind(9, m.width);
    s.run();
    m.id = sqlite3_last_insert_rowid(impl_->db);
    impl_->index_row("markings", m.id, m.geometry);
    return m.id;
}

void Store::update_marking(const Marking& m) {
    Stmt s(impl_->db, "UPDATE markings SET marking = ?, style = ?, geom = ?, colour = ?, width_m = ? WHERE id = ?");
    s.bind(1, std::string(to_string(m.kind))).bind(2, std::string(to_string(m.style)));
    s.bind_blob(3, detail::spatialite_linestring(m.geometry, 4326));
    s.bind(4, std::string(to_string(m.colour))).bind(5, m.width).bind(6, m.id);
    s.run();
    if (sqlite3_changes(impl_->db) != 1) throw DatabaseError("no marking " + std::to_string(m.id) + " to update");
}

void Store::delete_marking(std::int64_t id) {
    Stmt s(impl_->db, "DELETE FROM markings WHERE id = ?");
    s.bind(1, id);
    s.run();
    if (sqlite3_changes(impl_->db) != 1) throw DatabaseError("no marking " + std::to_string(id) + " to delete");
}

void Store::update_transverse(const TransverseMarking& t) {
    Stmt s(impl_->db, "UPDATE transverse_markings SET kind = ?, style = ?, direction = ?, depth_m = ?, geom = ? WHERE id = ?");
    s.bind(1, std::string(to_string(t.kind))).bind(2, std::string(to_string(t.style))).bind(3, std::string(to_string(t.direction)));
    s.bind(4, t.depth).bind_blob(5, detail::spatialite_linestring(t.geometry, 4326)).bind(6, t.id);
    s.run();
    if (sqlite3_changes(impl_->db) != 1) throw DatabaseError("no transverse marking " + std::to_string(t.id) + " to update");
}

void Store::delete_transverse(std::int64_t id) {
    Stmt s(impl_->db, "DELETE FROM transverse_markings WHERE id = ?");
    s.bind(1, id);
    s.run();
    if (sqlite3_changes(impl_->db) != 1) throw DatabaseError("no transverse marking " + std::to_string(id) + " to delete");
}

void Store::set_review_status(std::int64_t junction_id, ReviewStatus status) {
    Stmt s(impl_->db, "UPDATE junctions SET review_status = ? WHERE id = ?");
    s.bind(1, std::string(to_string(status))).bind(2, junction_id);
    s.run();
    if (sqlite3_changes(impl_->db) != 1) throw DatabaseError("no junction " + std::to_string(junction_id));
}

std::int64_t Store::insert_edit(const Edit& e) {
    Stmt s(impl_->db,
           "INSERT INTO edits (time, object, object_id, action, osm_way_id, position, before_json, after_json) VALUES (?,?,?,?,?,?,?,?)");
    s.bind(1, e.time).bind(2, e.object).bind(3, e.object_id).bind(4, e.action).bind(5, e.osm_way_id).bind(6, e.position);
    s.bind(7, e.before_json).bind(8, e.after_json);
    s.run();
    return sqlite3_last_insert_rowid(impl_->db);
}

void Store::for_each_edit(const std::function<void(const Edit&)>& fn) const {
    Stmt s(impl_->db, "SELECT id, time, object, object_id, action, osm_way_id, position, before_json, after_json FROM edits ORDER BY id");
    while (s.step()) {
        Edit e;
        e.id = s.col_int(0), e.time = s.col_text(1), e.object = s.col_text(2), e.object_id = s.col_int(3);
        e.action = s.col_text(4), e.osm_way_id = s.col_int(5), e.position = static_cast<int>(s.col_int(6));
        e.before_json = s.col_text(7), e.after_json = s.col_text(8);
        fn(e);
    }
}

std::int64_t Store::insert_junction(Junction& j) {
    auto& s = impl_->insert_junction;
    if (!s.prepared()) {
        s = Stmt(impl_->db,
                 "INSERT INTO junctions (osm_node_ids, degree, kind, complexity, review_status, geom, review_reason) "
                 "VALUES (?,?,?,?,?,?,?)");
    }
    std::string ids = "[";
    for (std::size_t i = 0; i < j.osm_node_ids.size(); ++i) ids += (i ? "," : "") + std::to_string(j.osm_node_ids[i]);
    ids += "]";
    s.bind(1, ids).bind(2, j.degree).bind(3, std::string(to_string(j.kind))).bind(4, j.complexity);
    s.bind(5, std::string(to_string(j.review_status))).bind_blob(6, detail::spatialite_polygon(j.polygon, 4326));
    s.bind(7, j.review_reason);
    s.run();
    j.id = sqlite3_last_insert_rowid(impl_->db);
    impl_->index_row("junctions", j.id, j.polygon);
    return j.id;
}

std::int64_t Store::insert_transverse(TransverseMarking& t) {
    auto& s = impl_->insert_transverse;
    if (!s.prepared()) {
        s = Stmt(impl_->db,
                 "INSERT INTO transverse_markings (road_id, osm_node_id, kind, style, direction, depth_m, source, geom) "
                 "VALUES (?,?,?,?,?,?,?,?)");
    }
    s.bind(1, t.road_id).bind(2, t.osm_node_id).bind(3, std::string(to_string(t.kind)));
    s.bind(4, std::string(to_string(t.style))).bind(5, std::string(to_string(t.direction))).bind(6, t.depth);
    s.bind(7, t.source).bind_blob(8, detail::spatialite_linestring(t.geometry, 4326));
    s.run();
    t.id = sqlite3_last_insert_rowid(impl_->db);
    impl_->index_row("transverse_markings", t.id, t.geometry);
    return t.id;
}

void Store::for_each_transverse(const std::function<void(const TransverseMarking&)>& fn) const {
    if (impl_->user_version() < 7) return;
    Stmt s(impl_->db, "SELECT id, road_id, osm_node_id, kind, style, direction, depth_m, source, geom "
                      "FROM transverse_markings ORDER BY id");
    while (s.step()) {
        TransverseMarking t;
        t.id = s.col_int(0);
        t.road_id = s.col_int(1);
        t.osm_node_id = s.col_int(2);
        const auto kind = s.col_text(3), style = s.col_text(4), dir = s.col_text(5);
        const auto k = transverse_kind_from(kind);
        const auto st = transverse_style_from(style);
        const auto d = direction_from(dir);
        if (!k || !st || !d) throw DatabaseError("transverse marking " + std::to_string(t.id) + " has unknown kind/style/direction '" +
                                                 kind + "'/'" + style + "'/'" + dir + "'");
        t.kind = *k, t.style = *st, t.direction = *d;
        t.depth = s.col_double(6);
        t.source = s.col_text(7);
        t.geometry = s.col_linestring(8, "transverse_markings", t.id);
        fn(t);
    }
}

std::int64_t Store::insert_symbol(SurfaceSymbol& y) {
    auto& s = impl_->insert_symbol;
    if (!s.prepared()) {
        s = Stmt(impl_->db,
                 "INSERT INTO surface_symbols (road_id, osm_way_id, lane, kind, value, direction, bearing_deg, length_m, geom) "
                 "VALUES (?,?,?,?,?,?,?,?,?)");
    }
    s.bind(1, y.road_id).bind(2, y.osm_way_id).bind(3, y.lane).bind(4, std::string(to_string(y.kind)));
    s.bind(5, y.value).bind(6, std::string(to_string(y.direction))).bind(7, y.bearing).bind(8, y.length);
    s.bind_blob(9, detail::spatialite_point(y.at, 4326));
    s.run();
    y.id = sqlite3_last_insert_rowid(impl_->db);
    impl_->index_row("surface_symbols", y.id, {y.at});
    return y.id;
}

void Store::for_each_symbol(const std::function<void(const SurfaceSymbol&)>& fn) const {
    if (impl_->user_version() < 8) return;
    Stmt s(impl_->db, "SELECT id, road_id, osm_way_id, lane, kind, value, direction, bearing_deg, length_m, geom "
                      "FROM surface_symbols ORDER BY id");
    while (s.step()) {
        SurfaceSymbol y;
        y.id = s.col_int(0);
        y.road_id = s.col_int(1);
        y.osm_way_id = s.col_int(2);
        y.lane = static_cast<int>(s.col_int(3));
        const auto kind = s.col_text(4), dir = s.col_text(6);
        const auto k = symbol_kind_from(kind);
        const auto d = direction_from(dir);
        if (!k || !d || *d == Direction::both)
            throw DatabaseError("surface symbol " + std::to_string(y.id) + " has unknown kind/direction '" + kind + "'/'" + dir + "'");
        y.kind = *k, y.direction = *d;
        y.value = s.col_text(5);
        y.bearing = s.col_double(7);
        y.length = s.col_double(8);
        y.at = s.col_point(9, "surface_symbols", y.id);
        fn(y);
    }
}

void Store::set_road_junction(std::int64_t road_id, std::int64_t junction_id) {
    Stmt s(impl_->db, "UPDATE roads SET junction_id = ? WHERE id = ?");
    s.bind(1, junction_id).bind(2, road_id).run();
}

void Store::for_each_junction(const std::function<void(const Junction&)>& fn) const {
    // A map of schema 3 opened read-only (not migrated) has no review_reason column.
    const bool reasons = impl_->user_version() >= 4;
    Stmt s(impl_->db, std::string("SELECT id, osm_node_ids, degree, kind, complexity, review_status, geom, ") +
                          (reasons ? "review_reason" : "''") + " FROM junctions ORDER BY id");
    while (s.step()) {
        Junction j;
        j.id = s.col_int(0);
        const std::string ids = s.col_text(1);
        std::size_t pos = 0;
        while ((pos = ids.find_first_of("-0123456789", pos)) != std::string::npos) {
            std::size_t end = ids.find_first_not_of("-0123456789", pos);
            j.osm_node_ids.push_back(std::stoll(ids.substr(pos, end - pos)));
            pos = end;
        }
        j.degree = static_cast<int>(s.col_int(2));
        const auto kind = s.col_text(3);
        const auto review = s.col_text(5);
        auto k = junction_kind_from(kind);
        auto r = review_status_from(review);
        if (!k || !r) throw DatabaseError("junction " + std::to_string(j.id) + " has unknown kind/review_status");
        j.kind = *k;
        j.complexity = s.col_double(4);
        j.review_status = *r;
        j.polygon = s.col_polygon(6, "junctions", j.id);
        j.review_reason = s.col_text(7);
        fn(j);
    }
}

void Store::for_each_road(const std::function<void(const Road&)>& fn) const {
    Stmt s(impl_->db,
           "SELECT id, osm_way_id, highway, name, layout, tags, geom, from_node, to_node, "
           "coalesce(junction_id, 0) FROM roads ORDER BY id");
    while (s.step()) {
        Road r;
        r.id = s.col_int(0);
        r.osm_way_id = s.col_int(1);
        r.highway = s.col_text(2);
        r.name = s.col_text(3);
        r.layout = layout_from_json(s.col_text(4));
        r.tags_json = s.col_text(5);
        r.geometry = s.col_linestring(6, "roads", r.id);
        r.from_node = s.col_int(7);
        r.to_node = s.col_int(8);
        r.junction_id = s.col_int(9);
        fn(r);
    }
}

std::int64_t Store::rebuild_successors(double tolerance_m) {
    if (!(tolerance_m > 0 && tolerance_m <= 1)) throw DatabaseError("successor tolerance " + std::to_string(tolerance_m) + " m is not in (0, 1]");
    struct End {
        std::int64_t id;
        double x, y; ///< metres, an equirectangular frame at the map's mean latitude (exact enough within 1 m)
    };
    double lat_sum = 0;
    Stmt s(impl_->db, "SELECT id, geom FROM markings ORDER BY id");
    std::vector<std::pair<std::int64_t, std::pair<LonLat, LonLat>>> ends;
    while (s.step()) {
        const std::int64_t id = s.col_int(0);
        const auto g = s.col_linestring(1, "markings", id);
        if (g.size() < 2) continue;
        ends.push_back({id, {g.front(), g.back()}});
        lat_sum += g.front().lat;
    }
    exec(impl_->db, "DELETE FROM marking_successors", "clear successors");
    if (ends.empty()) return 0;
    const double lat0 = lat_sum / static_cast<double>(ends.size());
    const double kx = 111320.0 * std::cos(lat0 * std::numbers::pi / 180), ky = 110574.0;
    // The starts in the project's sparse hash grid, cells of the tolerance; a last point looks at the
    // cells within the tolerance around it.
    std::vector<End> starts;
    SegmentCells grid(tolerance_m);
    for (const auto& [id, e] : ends) {
        starts.push_back({id, e.first.lon * kx, e.first.lat * ky});
        grid.insert(starts.back().x, starts.back().y, starts.back().x, starts.back().y, static_cast<int>(starts.size() - 1));
    }
    Stmt ins(impl_->db, "INSERT OR IGNORE INTO marking_successors (marking_id, successor_id) VALUES (?, ?)");
    std::int64_t links = 0;
    for (const auto& [marking, e] : ends) {
        const std::int64_t id = marking; // a plain variable: clang's lambdas do not capture bindings
        const double x = e.second.lon * kx, y = e.second.lat * ky;
        std::vector<std::int64_t> found;
        grid.for_each_near(x, y, tolerance_m, [&](const std::vector<int>& cell) {
            for (const int k : cell)
                if (starts[static_cast<std::size_t>(k)].id != id && std::hypot(starts[static_cast<std::size_t>(k)].x - x, starts[static_cast<std::size_t>(k)].y - y) <= tolerance_m)
                    found.push_back(starts[static_cast<std::size_t>(k)].id);
        });
        std::sort(found.begin(), found.end());
        for (const auto to : found) {
            ins.bind(1, id).bind(2, to).run();
            ++links;
        }
    }
    return links;
}

std::vector<std::pair<std::int64_t, std::int64_t>> Store::successors() const {
    std::vector<std::pair<std::int64_t, std::int64_t>> out;
    if (impl_->user_version() < 5) return out;
    Stmt s(impl_->db, "SELECT marking_id, successor_id FROM marking_successors ORDER BY marking_id, successor_id");
    while (s.step()) out.emplace_back(s.col_int(0), s.col_int(1));
    return out;
}

void Store::for_each_marking(const std::function<void(const Marking&)>& fn) const {
    // Maps before migration 010 (opened read-only) have white lines of the default width.
    Stmt s(impl_->db, std::string("SELECT id, road_id, osm_way_id, marking, style, position, offset_m, geom, ") +
                          (impl_->user_version() >= 10 ? "colour, width_m" : "'white', 0.12") + " FROM markings ORDER BY id");
    while (s.step()) {
        Marking m;
        m.id = s.col_int(0);
        m.road_id = s.col_int(1);
        m.osm_way_id = s.col_int(2);
        const auto kind = s.col_text(3);
        const auto style = s.col_text(4);
        auto k = marking_kind_from(kind);
        auto st = marking_style_from(style);
        if (!k || !st) throw DatabaseError("marking " + std::to_string(m.id) + " has unknown marking/style '" +
                                           kind + "'/'" + style + "'");
        m.kind = *k;
        m.style = *st;
        m.position = static_cast<int>(s.col_int(5));
        m.offset = s.col_double(6);
        m.geometry = s.col_linestring(7, "markings", m.id);
        const auto colour = s.col_text(8);
        const auto c = paint_colour_from(colour);
        m.width = s.col_double(9);
        if (!c || !(m.width > 0.0 && m.width <= 1.0))
            throw DatabaseError("marking " + std::to_string(m.id) + " has an unknown colour '" + colour + "' or a width of " + std::to_string(m.width) + " m");
        m.colour = *c;
        fn(m);
    }
}

std::vector<MapSegment> Store::segments_near(LonLat p, double radius_m, bool across) const {
    auto& s = impl_->near;
    if (!s.prepared()) {
        s = Stmt(impl_->db,
                 "SELECT id, marking, style, geom FROM markings WHERE ROWID IN (SELECT pkid FROM "
                 "idx_markings_geom WHERE xmax >= ? AND xmin <= ? AND ymax >= ? AND ymin <= ?)");
    }
    const NearFrame frame(p);
    const Box q = frame.box(radius_m);
    s.bind(1, q.min_lon).bind(2, q.max_lon).bind(3, q.min_lat).bind(4, q.max_lat);
    std::vector<MapSegment> out;
    while (s.step()) {
        const auto id = s.col_int(0);
        const auto kind = marking_kind_from(s.col_text(1)).value_or(MarkingKind::border);
        const auto style = marking_style_from(s.col_text(2)).value_or(MarkingStyle::solid);
        const auto g = s.col_linestring(3, "markings", id);
        for (std::size_t i = 0; i + 1 < g.size(); ++i) {
            if (frame.distance(g[i], g[i + 1]) <= radius_m) out.push_back({g[i], g[i + 1], id, kind, style});
        }
    }
    s.reset();
    if (!across || impl_->user_version() < 7) return out;
    auto& t = impl_->near_across;
    if (!t.prepared()) {
        t = Stmt(impl_->db,
                 "SELECT id, kind, style, depth_m, geom FROM transverse_markings WHERE ROWID IN (SELECT pkid FROM "
                 "idx_transverse_markings_geom WHERE xmax >= ? AND xmin <= ? AND ymax >= ? AND ymin <= ?)");
    }
    t.bind(1, q.min_lon).bind(2, q.max_lon).bind(3, q.min_lat).bind(4, q.max_lat);
    while (t.step()) {
        TransverseMarking m;
        m.id = t.col_int(0);
        const auto k = transverse_kind_from(t.col_text(1));
        const auto st = transverse_style_from(t.col_text(2));
        if (!k || !st) continue;
        m.kind = *k, m.style = *st, m.depth = t.col_double(3);
        m.geometry = t.col_linestring(4, "transverse_markings", m.id);
        for (const auto& g : seen_lines(m)) {
            for (std::size_t i = 0; i + 1 < g.size(); ++i) {
                if (frame.distance(g[i], g[i + 1]) <= radius_m) out.push_back({g[i], g[i + 1], m.id, MarkingKind::border, MarkingStyle::solid, true});
            }
        }
    }
    t.reset();
    return out;
}

StoreCounts Store::counts() const {
    StoreCounts c;
    c.roads = query_int("SELECT count(*) FROM roads");
    c.markings = query_int("SELECT count(*) FROM markings");
    Stmt k(impl_->db, "SELECT marking, count(*) FROM markings GROUP BY marking ORDER BY marking");
    while (k.step()) c.markings_by_kind[k.col_text(0)] = k.col_int(1);
    Stmt st(impl_->db, "SELECT style, count(*) FROM markings GROUP BY style ORDER BY style");
    while (st.step()) c.markings_by_style[st.col_text(0)] = st.col_int(1);
    // The paint (migration 010; a map before it: every line white, 0.12 m).
    if (impl_->user_version() >= 10) {
        Stmt pt(impl_->db, "SELECT colour || ' ' || printf('%.2f', width_m), count(*) FROM markings GROUP BY 1 ORDER BY 1");
        while (pt.step()) c.markings_by_paint[pt.col_text(0)] = pt.col_int(1);
    } else if (c.markings > 0) {
        c.markings_by_paint["white 0.12"] = c.markings;
    }
    if (impl_->user_version() >= 7) {
        c.transverse = query_int("SELECT count(*) FROM transverse_markings");
        Stmt tk(impl_->db, "SELECT kind, count(*) FROM transverse_markings GROUP BY kind ORDER BY kind");
        while (tk.step()) c.transverse_by_kind[tk.col_text(0)] = tk.col_int(1);
    }
    if (impl_->user_version() >= 8) {
        c.symbols = query_int("SELECT count(*) FROM surface_symbols");
        Stmt sk(impl_->db, "SELECT kind, count(*) FROM surface_symbols GROUP BY kind ORDER BY kind");
        while (sk.step()) c.symbols_by_kind[sk.col_text(0)] = sk.col_int(1);
    }
    c.junctions = query_int("SELECT count(*) FROM junctions");
    Stmt jk(impl_->db, "SELECT kind, count(*) FROM junctions GROUP BY kind ORDER BY kind");
    while (jk.step()) c.junctions_by_kind[jk.col_text(0)] = jk.col_int(1);
    Stmt jr(impl_->db, "SELECT review_status, count(*) FROM junctions GROUP BY review_status ORDER BY review_status");
    while (jr.step()) c.junctions_by_review[jr.col_text(0)] = jr.col_int(1);
    return c;
}

Box Store::bounds() const {
    Stmt s(impl_->db,
           "SELECT min(MbrMinX(geom)), min(MbrMinY(geom)), max(MbrMaxX(geom)), max(MbrMaxY(geom)) FROM "
           "(SELECT geom FROM roads UNION ALL SELECT geom FROM markings)");
    Box b;
    if (s.step() && !s.col_null(0)) {
        b = {s.col_double(0), s.col_double(1), s.col_double(2), s.col_double(3)};
    }
    return b;
}

std::int64_t Store::query_int(const std::string& sql) const {
    Stmt s(impl_->db, sql);
    if (!s.step()) throw DatabaseError("no result from '" + sql + "'");
    return s.col_int(0);
}

sqlite3* Store::handle() const { return impl_->db; }

} // namespace lanemap
