#pragma once
// The SpatiaLite map database: open/create, migrations, transactions, reads and writes.
// The only place in lanemap that speaks SQL.
#include "lanemap/map/model.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

struct sqlite3;

namespace lanemap {

/// The schema version this build writes and reads (the highest migration in schema/sql).
int latest_schema_version();
/// The library version, written into meta.generator_version.
const char* library_version();

struct StoreCounts {
    std::int64_t roads = 0;
    std::int64_t markings = 0;
    std::int64_t junctions = 0;
    std::map<std::string, std::int64_t> junctions_by_kind;
    std::map<std::string, std::int64_t> junctions_by_review; ///< 'unreviewed', 'reviewed', 'needs_fix'
    std::map<std::string, std::int64_t> markings_by_kind;  ///< 'middle', 'border'
    std::map<std::string, std::int64_t> markings_by_style; ///< 'solid', ...
    std::map<std::string, std::int64_t> markings_by_paint; ///< 'white 0.12', 'yellow 0.15', ...: colour and width (m)
    std::int64_t transverse = 0;                            ///< stop lines, give-way lines, crossings
    std::map<std::string, std::int64_t> transverse_by_kind; ///< 'stop_line', 'give_way_line', 'crossing'
    std::int64_t symbols = 0;                               ///< arrows and lane symbols
    std::map<std::string, std::int64_t> symbols_by_kind;    ///< 'arrow', 'bus', 'bicycle'
};

class Store {
public:
    enum class Mode { read_only, read_write };

    /// Creates a new database at `path` (the file must not exist) with the latest schema.
    static Store create(const std::string& path);
    /// Opens an existing map. In read_write mode older schemas are migrated; a newer schema than this
    /// build knows, or a file that is not a lanemap map, throws InputError.
    static Store open(const std::string& path, Mode mode = Mode::read_only);

    Store(Store&&) noexcept;
    Store& operator=(Store&&) noexcept;
    ~Store();

    int schema_version() const;

    /// Speed settings for a throw-away file written in one go (no journal, no fsync until close).
    void set_bulk_mode();
    /// For bulk loads: SpatiaLite's per-row triggers (they prepare SQL on every insert) are suspended
    /// and the inserts fill the spatial indexes themselves ...
    void suspend_spatial_indexes();
    /// During a bulk load into an empty map whose rows were copied by SQL of the caller's own (not
    /// through the insert_* calls; lanemap merge): every row's box into its table's R*Tree, one
    /// statement a table.
    void index_copied_rows();
    /// ... until the triggers come back. Only rows inserted through this Store between the two calls.
    void restore_spatial_indexes();

    void begin();
    void commit();
    void rollback();

    /// Writes a consistent copy of the whole database to `path` (SQLite's VACUUM INTO: what is
    /// committed, compacted; the file must not exist). The editor's Save As starts from it.
    void copy_to(const std::string& path) const;

    void set_meta(const std::string& key, const std::string& value);
    /// Stores `qml` as the default QGIS style of `table` (its geometry column `column`) in
    /// layer_styles, named "lanemap", replacing lanemap's earlier one (a user's own styles stay).
    void set_default_layer_style(const std::string& table, const std::string& column, const std::string& qml, const std::string& description);
    std::optional<std::string> meta(const std::string& key) const;
    std::map<std::string, std::string> all_meta() const;

    /// Inserts and returns the new row id (also stored into road.id / marking.id).
    std::int64_t insert_road(Road& road);
    std::int64_t insert_marking(Marking& marking);
    std::int64_t insert_junction(Junction& junction);
    std::int64_t insert_transverse(TransverseMarking& marking);
    std::int64_t insert_symbol(SurfaceSymbol& symbol);
    /// Marks the roads with these ids as lying inside the junction.
    void set_road_junction(std::int64_t road_id, std::int64_t junction_id);

    /// Replaces a marking's geometry, marking kind and style (the editor's modify). DatabaseError if absent.
    void update_marking(const Marking& marking);
    /// Deletes a marking (the editor's delete).
    void delete_marking(std::int64_t id);
    /// Replaces a line across the road's geometry, kind, style, direction and depth; deletes one (the
    /// editor's). DatabaseError if absent.
    void update_transverse(const TransverseMarking& marking);
    void delete_transverse(std::int64_t id);
    void set_review_status(std::int64_t junction_id, ReviewStatus status);
    /// One recorded edit; returns its id.
    std::int64_t insert_edit(const Edit& edit);
    void for_each_edit(const std::function<void(const Edit&)>& fn) const;

    /// Recomputes the markings' topology (table marking_successors) from their geometry: B succeeds A
    /// where A's last point lies within `tolerance_m` metres (0 < tolerance_m <= 1) of B's first. Call
    /// it after writing markings, inside the write's transaction. Returns the number of links.
    std::int64_t rebuild_successors(double tolerance_m = 0.01);
    /// The links (marking id, successor id), in order; none for a map of schema 4 or older opened
    /// read-only.
    std::vector<std::pair<std::int64_t, std::int64_t>> successors() const;

    void for_each_road(const std::function<void(const Road&)>& fn) const;
    void for_each_marking(const std::function<void(const Marking&)>& fn) const;
    void for_each_junction(const std::function<void(const Junction&)>& fn) const;
    /// Stop lines, give-way lines and crossings in id order; none for a map of schema 6 or older
    /// opened read-only.
    void for_each_transverse(const std::function<void(const TransverseMarking&)>& fn) const;
    /// Turn arrows and lane symbols in id order; none for a map of schema 7 or older opened read-only.
    void for_each_symbol(const std::function<void(const SurfaceSymbol&)>& fn) const;

    /// Marking segments with any point within `radius_m` metres of p (R*Tree, then exact distance);
    /// with `across`, also the lines seen of paint across the road (transverse_lines.hpp), `across` set.
    std::vector<MapSegment> segments_near(LonLat p, double radius_m, bool across = false) const;

    StoreCounts counts() const;
    /// Bounds of all marking and road geometry; invalid Box when empty.
    Box bounds() const;

    /// Runs a query returning one integer (for checks and tests), e.g. "SELECT count(*) FROM markings".
    std::int64_t query_int(const std::string& sql) const;

    sqlite3* handle() const;

private:
    struct Impl;
    explicit Store(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

/// Commits on commit(), rolls back if destroyed without it.
class Transaction {
public:
    explicit Transaction(Store& store) : store_(store) { store_.begin(); }
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    ~Transaction() {
        if (!done_) {
            try { store_.rollback(); } catch (...) {}
        }
    }
    void commit() {
        store_.commit();
        done_ = true;
    }

private:
    Store& store_;
    bool done_ = false;
};

} // namespace lanemap
