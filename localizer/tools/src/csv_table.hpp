#pragma once
// The one CSV reader of the tools: a header line, then rows of comma-separated fields (no quoting: the
// files are lanemap's own trajectories and comma2k19's tables of numbers). Shared by evaluate's
// trajectory reader and the drive fits (drive_csv).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace lanemap::loc::csv {

struct Table {
    std::string path;
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows; ///< an empty last field ("a,b,") is kept
    std::vector<int> lines;                     ///< per row, its line in the file (the header is line 1)

    /// The column named `name`, nullopt when the header has none.
    std::optional<std::size_t> column(const std::string& name) const;
    /// The number in row r, column c: the whole field, finite, |value| <= limit. InputError
    /// "'PATH' line N: COLUMN 'FIELD' is not a number in range" otherwise.
    double number(std::size_t r, std::size_t c, double limit) const;
};

/// Reads the file; empty lines are skipped. InputError "cannot read WHAT'PATH'" when it cannot be opened.
Table read(const std::string& path, const std::string& what = "");

} // namespace lanemap::loc::csv
