#pragma once
// Tag sets and the parsing of single tag values (counts, widths, per-lane lists). Pure functions.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lanemap::gen {

/// The tags of one OSM object. Small (tens of entries): a vector scanned linearly beats a map.
class Tags {
public:
    Tags() = default;
    Tags(std::initializer_list<std::pair<std::string, std::string>> kv) : kv_(kv) {}

    void set(std::string key, std::string value);
    std::optional<std::string_view> get(std::string_view key) const;
    bool is(std::string_view key, std::string_view value) const;
    const std::vector<std::pair<std::string, std::string>>& items() const { return kv_; }
    /// All tags as a JSON object.
    std::string to_json() const;

private:
    std::vector<std::pair<std::string, std::string>> kv_;
};

/// Problems found while reading tags, counted by kind ("lanes: malformed value", ...).
struct Warnings {
    std::map<std::string, std::int64_t> by_kind;
    std::vector<std::string> messages; ///< filled only when keep_messages
    bool keep_messages = false;

    void add(const std::string& kind, const std::string& detail);
    std::int64_t total() const;
    void merge(const Warnings& other);
};

/// A lane count: digits only, 0..30. "abc", "-1", "2;3", "1.5" give nullopt.
std::optional<int> parse_count(std::string_view v);

/// OSM `layer`: an integer, negative below ground (OSM uses -5..5; -100..100 is read), with an
/// optional sign and spaces around. "abc", "1;2", "1.5", "" give nullopt.
std::optional<int> parse_layer(std::string_view v);

/// A road's layer from its tags (a missing tag is an empty view): `layer` where it parses, else 1 for
/// bridge=yes|viaduct, -1 for tunnel=yes, else 0. The one rule generate and validate share.
int road_layer(std::string_view layer, std::string_view bridge, std::string_view tunnel);

/// A length in metres from OSM's forms: "3.5", "3,5", "3.5 m", "350 cm", "12'", "12 ft", "12'6\"",
/// "12 ft 6 in", "14 in". Result in (0, 200]; anything else ("wide", "0", "-3") gives nullopt.
std::optional<double> parse_width(std::string_view v);

/// "a|b||c" -> {"a","b","","c"}.
std::vector<std::string_view> split_lanes(std::string_view v);

/// Trimmed of ASCII blanks.
std::string_view trim(std::string_view v);

} // namespace lanemap::gen
