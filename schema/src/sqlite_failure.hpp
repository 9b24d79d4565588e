#pragma once
// One message for a failed SQLite call, used by the store and the MBTiles writer: a full disk says
// so and names the folder (the file written is often a temporary beside the output), everything
// else is SQLite's own words after what was being done. Private to schema/.
#include <sqlite3.h>

#include <filesystem>
#include <string>

namespace lanemap::detail {

/// "no space left on the disk of 'FOLDER' (No space left on device)" for SQLITE_FULL on `db`;
/// otherwise "WHAT: SQLite's message".
inline std::string sqlite_failure(sqlite3* db, const std::string& what) {
    if (db && (sqlite3_errcode(db) & 0xff) == SQLITE_FULL) {
        const char* file = sqlite3_db_filename(db, "main");
        std::string dir = file ? std::filesystem::path(file).parent_path().string() : std::string();
        if (dir.empty()) dir = ".";
        return "no space left on the disk of '" + dir + "' (No space left on device)";
    }
    return what + ": " + (db ? sqlite3_errmsg(db) : "out of memory");
}

} // namespace lanemap::detail
