#pragma once
#include <vector>

namespace lanemap::detail {

/// One schema migration: applied when the database's version is below `version`.
struct Migration {
    int version;
    const char* name;
    const char* sql;
};

extern const std::vector<Migration> kMigrations;

} // namespace lanemap::detail
