// The empty map carried by the lanemap binary (schema/src/empty_map_template.hpp): what it writes is
// what Store::create makes from scratch, row for row, dated now; a template that does not fit (another
// schema version, not a map, not a zlib stream) is passed over for the map made from scratch.
#include "empty_map_template.hpp"
#include "lanemap/map/store.hpp"

#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

using namespace lanemap;

namespace {
using test::TempDir;

std::vector<std::string> rows(sqlite3* db, const std::string& sql) {
    std::vector<std::string> out;
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql << ": " << sqlite3_errmsg(db);
    while (s && sqlite3_step(s) == SQLITE_ROW) {
        std::string row;
        for (int c = 0; c < sqlite3_column_count(s); ++c) {
            const auto* t = sqlite3_column_text(s, c);
            row += (t ? reinterpret_cast<const char*>(t) : "NULL") + std::string("|");
        }
        out.push_back(row);
    }
    sqlite3_finalize(s);
    return out;
}

// Every table's rows (virtual tables and SQLite's own left out), the columns that date the file left out.
std::vector<std::string> content(const std::string& path) {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    std::vector<std::string> out = rows(db, "SELECT type, name, tbl_name, sql FROM sqlite_master ORDER BY name");
    for (const auto& t : rows(db, "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' AND sql NOT LIKE 'CREATE VIRTUAL%' ORDER BY name")) {
        const std::string table = t.substr(0, t.size() - 1);
        std::string cols;
        for (const auto& c : rows(db, "SELECT name FROM pragma_table_info('" + table + "')")) {
            const std::string col = c.substr(0, c.size() - 1);
            if (col == "timestamp" || col == "update_time") continue;
            cols += (cols.empty() ? "\"" : ", \"") + col + "\"";
        }
        auto table_rows = rows(db, "SELECT " + cols + " FROM \"" + table + "\"");
        std::sort(table_rows.begin(), table_rows.end());
        for (const auto& r : table_rows) out.push_back(table + ": " + r);
    }
    sqlite3_close(db);
    return out;
}

std::string single(const std::string& path, const std::string& sql) {
    sqlite3* db = nullptr;
    sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
    const auto r = rows(db, sql);
    sqlite3_close(db);
    return r.empty() ? "" : r.front();
}

// Store::create with `t` as the registered template (nullptr: none), the lanemap binary's put back after.
void create_with(const detail::EmptyMapTemplate* t, const std::string& path) {
    const auto* linked = detail::empty_map_template();
    detail::register_empty_map_template(t);
    try {
        Store::create(path);
    } catch (...) {
        detail::register_empty_map_template(linked);
        throw;
    }
    detail::register_empty_map_template(linked);
}
} // namespace

TEST(EmptyMap, TheTemplateHoldsWhatScratchMakes) {
    ASSERT_NE(detail::empty_map_template(), nullptr) << "this test links lanemap::map_template";
    EXPECT_EQ(detail::empty_map_template()->schema_version, latest_schema_version());
    TempDir tmp("empty-map");
    const auto fast = tmp.file("template.sqlite"), slow = tmp.file("scratch.sqlite");
    Store::create(fast);
    create_with(nullptr, slow);
    const auto a = content(fast), b = content(slow);
    EXPECT_GT(a.size(), 100u);
    EXPECT_EQ(a, b);
    // Dated now, like the one made from scratch.
    EXPECT_EQ(single(fast, "SELECT count(*) FROM spatialite_history WHERE substr(timestamp, 1, 10) <> strftime('%Y-%m-%d', 'now')"), "0|");
    EXPECT_EQ(single(fast, "SELECT count(*) FROM layer_styles WHERE substr(update_time, 1, 10) <> date('now')"), "0|");
    // A map like any other: written to and read back.
    auto store = Store::open(fast);
    EXPECT_EQ(store.schema_version(), latest_schema_version());
}

TEST(EmptyMap, WritesOnlyWhereNothingIs) {
    TempDir tmp("empty-map");
    const auto path = tmp.file("map.sqlite");
    ASSERT_TRUE(detail::write_empty_map_template(path, latest_schema_version()));
    EXPECT_FALSE(detail::write_empty_map_template(path, latest_schema_version())); // O_EXCL: never over a file
    EXPECT_FALSE(detail::write_empty_map_template(tmp.file("other.sqlite"), latest_schema_version() + 1));
    EXPECT_FALSE(std::filesystem::exists(tmp.file("other.sqlite")));
}

TEST(EmptyMap, ATemplateThatDoesNotFitIsPassedOver) {
    TempDir tmp("empty-map");
    create_with(nullptr, tmp.file("scratch.sqlite"));
    const auto want = content(tmp.file("scratch.sqlite"));
    // Not a map (a zlib stream of text), not a zlib stream, and a map of another schema version.
    const std::string text = "not an SQLite database, but the right size for nothing";
    std::vector<unsigned char> packed(compressBound(static_cast<uLong>(text.size())));
    uLongf packed_size = static_cast<uLongf>(packed.size());
    ASSERT_EQ(compress(packed.data(), &packed_size, reinterpret_cast<const Bytef*>(text.data()), static_cast<uLong>(text.size())), Z_OK);
    const detail::EmptyMapTemplate not_a_map{packed.data(), packed_size, text.size(), latest_schema_version()};
    const unsigned char junk[] = {1, 2, 3, 4, 5, 6, 7, 8};
    const detail::EmptyMapTemplate not_zlib{junk, sizeof junk, 4096, latest_schema_version()};
    const detail::EmptyMapTemplate* linked = detail::empty_map_template();
    ASSERT_NE(linked, nullptr);
    const detail::EmptyMapTemplate old_schema{linked->deflated, linked->deflated_size, linked->size, latest_schema_version() - 1};
    int i = 0;
    for (const auto* t : {&not_a_map, &not_zlib, &old_schema}) {
        const auto path = tmp.file("map" + std::to_string(i++) + ".sqlite");
        create_with(t, path);
        EXPECT_EQ(content(path), want) << path;
    }
}
