#include "csv_table.hpp"

#include "lanemap/map/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

namespace lanemap::loc::csv {
namespace {

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

} // namespace

std::optional<std::size_t> Table::column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    return static_cast<std::size_t>(it - header.begin());
}

double Table::number(std::size_t r, std::size_t c, double limit) const {
    const std::string& v = rows[r][c];
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(d) || std::fabs(d) > limit)
        throw InputError("'" + path + "' line " + std::to_string(lines[r]) + ": " + (c < header.size() ? header[c] : "column " + std::to_string(c + 1)) +
                         " '" + printable(v, 40) + "' is not a number in range");
    return d;
}

Table read(const std::string& path, const std::string& what) {
    std::ifstream f(path);
    if (!f) throw InputError("cannot read " + what + "'" + path + "'");
    Table t;
    t.path = path;
    std::string line;
    if (std::getline(f, line)) t.header = split(line);
    int n = 1;
    while (std::getline(f, line)) {
        ++n;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        t.rows.push_back(split(line));
        t.lines.push_back(n);
    }
    return t;
}

} // namespace lanemap::loc::csv
