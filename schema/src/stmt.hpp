#pragma once
// A prepared SQLite statement and a one-shot exec, for the schema library's own SQL (store, merge).
#include "lanemap/map/error.hpp"
#include "lanemap/map/model.hpp"
#include "sqlite_failure.hpp"
#include "wkb.hpp"

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lanemap::detail {

/// A prepared statement, finalized on destruction.
class Stmt {
public:
    Stmt() = default;
    Stmt(sqlite3* db, const std::string& sql) : db_(db) {
        if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) {
            throw DatabaseError(detail::sqlite_failure(db, "cannot prepare a query"));
        }
    }
    Stmt(const Stmt&) = delete;
    Stmt& operator=(const Stmt&) = delete;
    Stmt(Stmt&& o) noexcept : db_(o.db_), s_(std::exchange(o.s_, nullptr)) {}
    Stmt& operator=(Stmt&& o) noexcept {
        std::swap(db_, o.db_);
        std::swap(s_, o.s_);
        return *this;
    }
    ~Stmt() { sqlite3_finalize(s_); }
    bool prepared() const { return s_ != nullptr; }

    Stmt& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(s_, i, v)); }
    Stmt& bind(int i, int v) { return check(sqlite3_bind_int(s_, i, v)); }
    Stmt& bind(int i, double v) { return check(sqlite3_bind_double(s_, i, v)); }
    Stmt& bind(int i, const std::string& v) {
        return check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    }
    Stmt& bind_blob(int i, const std::string& v) {
        return check(sqlite3_bind_blob(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    }
    Stmt& bind_null(int i) { return check(sqlite3_bind_null(s_, i)); }
    /// Column `col` of `from`'s current row, as it is (type and bytes): copies a row between databases.
    Stmt& bind_column(int i, const Stmt& from, int col) { return check(sqlite3_bind_value(s_, i, sqlite3_column_value(from.s_, col))); }

    /// True while a row is available.
    bool step() {
        const int rc = sqlite3_step(s_);
        if (rc == SQLITE_ROW) return true;
        if (rc == SQLITE_DONE) return false;
        throw DatabaseError(detail::sqlite_failure(db_, "query failed"));
    }
    void run() {
        while (step()) {
        }
        reset();
    }
    void reset() {
        sqlite3_reset(s_);
        sqlite3_clear_bindings(s_);
    }

    std::int64_t col_int(int i) const { return sqlite3_column_int64(s_, i); }
    double col_double(int i) const { return sqlite3_column_double(s_, i); }
    bool col_null(int i) const { return sqlite3_column_type(s_, i) == SQLITE_NULL; }
    std::string col_text(int i) const {
        const auto* t = sqlite3_column_text(s_, i);
        return t ? std::string(reinterpret_cast<const char*>(t), sqlite3_column_bytes(s_, i)) : std::string{};
    }
    /// The geometry column read raw and checked here (wkb.hpp), never through SpatiaLite's AsBinary():
    /// a damaged blob is an error naming the table and row, not a crash inside SpatiaLite.
    std::vector<LonLat> col_linestring(int i, const char* table, std::int64_t id) const {
        return col_geometry(i, table, id, detail::parse_spatialite_linestring);
    }
    std::vector<LonLat> col_polygon(int i, const char* table, std::int64_t id) const {
        return col_geometry(i, table, id, detail::parse_spatialite_polygon);
    }
    LonLat col_point(int i, const char* table, std::int64_t id) const {
        return col_geometry(i, table, id, [](const void* d, std::size_t n) { return std::vector<LonLat>{detail::parse_spatialite_point(d, n)}; }).front();
    }

private:
    template <typename Parse>
    std::vector<LonLat> col_geometry(int i, const char* table, std::int64_t id, Parse parse) const {
        try {
            return parse(sqlite3_column_blob(s_, i), static_cast<std::size_t>(sqlite3_column_bytes(s_, i)));
        } catch (const DatabaseError& e) {
            throw DatabaseError(std::string(table) + " row " + std::to_string(id) + ": " + e.what());
        }
    }
    Stmt& check(int rc) {
        if (rc != SQLITE_OK) throw DatabaseError(detail::sqlite_failure(db_, "bind failed"));
        return *this;
    }
    sqlite3* db_ = nullptr;
    sqlite3_stmt* s_ = nullptr;
};

inline void exec(sqlite3* db, const std::string& sql, const std::string& what) {
    char* err = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
        sqlite3_free(err);
        throw DatabaseError(detail::sqlite_failure(db, what));
    }
}

} // namespace lanemap::detail
