// The packed R*Tree fill (schema/src/rtree_bulk.hpp) against SQLite's own row-by-row inserts: the
// same entries stored to the bit, the same rows found by every query, a tree SQLite's rtreecheck()
// accepts and goes on updating.
#include "rtree_bulk.hpp"

#include "lanemap/map/error.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <random>
#include <set>
#include <string>
#include <vector>

using lanemap::detail::RtreeBox;
using lanemap::detail::rtree_fill;

namespace {

struct Db {
    sqlite3* db = nullptr;
    Db() { sqlite3_open(":memory:", &db); }
    ~Db() { sqlite3_close(db); }
    void exec(const std::string& sql) { ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db) << ": " << sql; }
    std::string text(const std::string& sql) {
        sqlite3_stmt* s = nullptr;
        sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr);
        std::string out;
        while (sqlite3_step(s) == SQLITE_ROW) {
            for (int c = 0; c < sqlite3_column_count(s); ++c) {
                const auto* t = sqlite3_column_text(s, c);
                out += (t ? reinterpret_cast<const char*>(t) : "NULL") + std::string(c + 1 < sqlite3_column_count(s) ? "|" : "\n");
            }
        }
        sqlite3_finalize(s);
        return out;
    }
    std::set<long long> ids(const std::string& table, double x0, double x1, double y0, double y1) {
        sqlite3_stmt* s = nullptr;
        sqlite3_prepare_v2(db, ("SELECT id FROM " + table + " WHERE xmax >= ?1 AND xmin <= ?2 AND ymax >= ?3 AND ymin <= ?4").c_str(), -1, &s, nullptr);
        sqlite3_bind_double(s, 1, x0), sqlite3_bind_double(s, 2, x1), sqlite3_bind_double(s, 3, y0), sqlite3_bind_double(s, 4, y1);
        std::set<long long> out;
        while (sqlite3_step(s) == SQLITE_ROW) out.insert(sqlite3_column_int64(s, 0));
        sqlite3_finalize(s);
        return out;
    }
};

/// Boxes of roads and lines: a few metres to a few hundred in size, around 9.5 E 47.1 N and
/// around the antimeridian's negative longitudes and southern latitudes (the roundings' other side), and points.
std::vector<RtreeBox> boxes(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<RtreeBox> out;
    for (std::size_t i = 0; i < n; ++i) {
        const bool west = i % 3 == 0;
        const double x = west ? -179.9 + 0.2 * u(rng) : 9.5 + 0.1 * u(rng), y = west ? -41.3 + 0.1 * u(rng) : 47.1 + 0.1 * u(rng);
        const double w = i % 17 == 0 ? 0.0 : 0.003 * u(rng) * u(rng), h = i % 17 == 0 ? 0.0 : 0.003 * u(rng) * u(rng);
        out.push_back({static_cast<std::int64_t>(3 * i + 1), x, x + w, y, y + h});
    }
    return out;
}

void insert_rows(Db& d, const std::string& table, const std::vector<RtreeBox>& b) {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(d.db, ("INSERT INTO " + table + " VALUES (?,?,?,?,?)").c_str(), -1, &s, nullptr);
    for (const auto& e : b) {
        sqlite3_bind_int64(s, 1, e.id), sqlite3_bind_double(s, 2, e.x0), sqlite3_bind_double(s, 3, e.x1), sqlite3_bind_double(s, 4, e.y0),
            sqlite3_bind_double(s, 5, e.y1);
        sqlite3_step(s);
        sqlite3_reset(s);
    }
    sqlite3_finalize(s);
}

} // namespace

TEST(RtreeBulk, PackedTreeHoldsWhatInsertsHoldAndFindsTheSameRows) {
    for (const std::size_t n : {1, 50, 51, 52, 2601, 20000}) { // one leaf; full; one over; two levels full; three levels
        SCOPED_TRACE(n);
        Db d;
        d.exec("CREATE VIRTUAL TABLE packed USING rtree(id, xmin, xmax, ymin, ymax)");
        d.exec("CREATE VIRTUAL TABLE inserted USING rtree(id, xmin, xmax, ymin, ymax)");
        const auto b = boxes(n, 7 + static_cast<unsigned>(n));
        d.exec("BEGIN");
        rtree_fill(d.db, "packed", b);
        insert_rows(d, "inserted", b);
        d.exec("COMMIT");
        EXPECT_EQ(d.text("SELECT rtreecheck('packed')"), "ok\n");
        EXPECT_EQ(d.text("SELECT count(*) FROM packed"), std::to_string(n) + "\n");
        // Every entry stored as an INSERT stores it (float32, rounded outwards).
        EXPECT_EQ(d.text("SELECT * FROM packed ORDER BY id"), d.text("SELECT * FROM inserted ORDER BY id"));
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> u(0, 1);
        for (int q = 0; q < 200; ++q) {
            const bool west = q % 2 == 0;
            const double x = west ? -179.9 + 0.2 * u(rng) : 9.5 + 0.1 * u(rng), y = west ? -41.3 + 0.1 * u(rng) : 47.1 + 0.1 * u(rng);
            const double r = q % 10 == 0 ? 0.0 : 0.01 * u(rng);
            ASSERT_EQ(d.ids("packed", x - r, x + r, y - r, y + r), d.ids("inserted", x - r, x + r, y - r, y + r)) << "query " << q;
        }
        // SQLite goes on updating the packed tree as its own.
        d.exec("DELETE FROM packed WHERE id % 2 = 0");
        insert_rows(d, "packed", boxes(300, 99));
        EXPECT_EQ(d.text("SELECT rtreecheck('packed')"), "ok\n");
    }
}

TEST(RtreeBulk, TreeWithEntriesTakesTheRestRowByRow) {
    Db d;
    d.exec("CREATE VIRTUAL TABLE t USING rtree(id, xmin, xmax, ymin, ymax)");
    const auto b = boxes(500, 3);
    insert_rows(d, "t", std::vector<RtreeBox>(b.begin(), b.begin() + 100));
    rtree_fill(d.db, "t", std::vector<RtreeBox>(b.begin() + 100, b.end()));
    EXPECT_EQ(d.text("SELECT rtreecheck('t')"), "ok\n");
    EXPECT_EQ(d.text("SELECT count(*) FROM t"), "500\n");
}

TEST(RtreeBulk, AnEmptyBoxIsRefusedAsSqliteRefusesIt) {
    Db d;
    d.exec("CREATE VIRTUAL TABLE t USING rtree(id, xmin, xmax, ymin, ymax)");
    EXPECT_THROW(rtree_fill(d.db, "t", {{1, 9.5, 9.4, 47.0, 47.1}}), lanemap::DatabaseError);
    EXPECT_NE(sqlite3_exec(d.db, "INSERT INTO t VALUES (1, 9.5, 9.4, 47.0, 47.1)", nullptr, nullptr, nullptr), SQLITE_OK);
}

TEST(RtreeBulk, RoundingMatchesRtreeC) {
    // A double between two floats: the minimum goes to the lower, the maximum to the upper.
    const double v = 9.500000123, n = -9.500000123;
    EXPECT_LE(static_cast<double>(lanemap::detail::rtree_value_down(v)), v);
    EXPECT_GE(static_cast<double>(lanemap::detail::rtree_value_up(v)), v);
    EXPECT_LE(static_cast<double>(lanemap::detail::rtree_value_down(n)), n);
    EXPECT_GE(static_cast<double>(lanemap::detail::rtree_value_up(n)), n);
    EXPECT_EQ(lanemap::detail::rtree_value_down(0.5), 0.5f);
    EXPECT_EQ(lanemap::detail::rtree_value_up(0.5), 0.5f);
}
