#include "lanemap/generator/tags.hpp"

#include <nlohmann/json.hpp>

#include <cctype>
#include <charconv>
#include <cmath>

namespace lanemap::gen {

void Tags::set(std::string key, std::string value) {
    for (auto& [k, v] : kv_) {
        if (k == key) {
            v = std::move(value);
            return;
        }
    }
    kv_.emplace_back(std::move(key), std::move(value));
}

std::optional<std::string_view> Tags::get(std::string_view key) const {
    for (const auto& [k, v] : kv_) {
        if (k == key) return std::string_view(v);
    }
    return std::nullopt;
}

bool Tags::is(std::string_view key, std::string_view value) const {
    auto v = get(key);
    return v && *v == value;
}

std::string Tags::to_json() const {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& [k, v] : kv_) j[k] = v;
    // OSM data may carry invalid UTF-8; replace rather than fail the whole run.
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void Warnings::add(const std::string& kind, const std::string& detail) {
    ++by_kind[kind];
    if (keep_messages) messages.push_back(kind + ": " + detail);
}

std::int64_t Warnings::total() const {
    std::int64_t n = 0;
    for (const auto& [k, c] : by_kind) n += c;
    return n;
}

void Warnings::merge(const Warnings& other) {
    for (const auto& [k, c] : other.by_kind) by_kind[k] += c;
    if (keep_messages) messages.insert(messages.end(), other.messages.begin(), other.messages.end());
}

std::string_view trim(std::string_view v) {
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.front()))) v.remove_prefix(1);
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.back()))) v.remove_suffix(1);
    return v;
}

namespace {

// One to three digits and nothing else: their number.
std::optional<int> parse_digits(std::string_view v) {
    if (v.empty() || v.size() > 3) return std::nullopt;
    int n = 0;
    for (char c : v) {
        if (c < '0' || c > '9') return std::nullopt;
        n = n * 10 + (c - '0');
    }
    return n;
}

} // namespace

std::optional<int> parse_count(std::string_view v) {
    const auto n = parse_digits(trim(v));
    if (!n || *n > 30) return std::nullopt;
    return n;
}

std::optional<int> parse_layer(std::string_view v) {
    v = trim(v);
    bool negative = false;
    if (!v.empty() && (v.front() == '-' || v.front() == '+')) negative = v.front() == '-', v.remove_prefix(1);
    const auto n = parse_digits(v);
    if (!n || *n > 100) return std::nullopt;
    return negative ? -*n : *n;
}

int road_layer(std::string_view layer, std::string_view bridge, std::string_view tunnel) {
    if (const auto l = parse_layer(layer)) return *l;
    if (bridge == "yes" || bridge == "viaduct") return 1;
    if (tunnel == "yes") return -1;
    return 0;
}

namespace {

/// Reads a non-negative decimal number ("3.5" or "3,5") from the front of v.
std::optional<double> take_number(std::string_view& v) {
    std::string digits;
    std::size_t i = 0;
    bool sep = false;
    while (i < v.size()) {
        const char c = v[i];
        if (c >= '0' && c <= '9') {
            digits.push_back(c);
        } else if ((c == '.' || c == ',') && !sep) {
            sep = true;
            digits.push_back('.');
        } else {
            break;
        }
        ++i;
    }
    if (digits.empty() || digits == ".") return std::nullopt;
    double out = 0.0;
    auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), out);
    if (ec != std::errc{} || ptr != digits.data() + digits.size()) return std::nullopt;
    v.remove_prefix(i);
    return out;
}

std::string lower(std::string_view v) {
    std::string s(v);
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

} // namespace

std::optional<double> parse_width(std::string_view v) {
    v = trim(v);
    auto value = take_number(v);
    if (!value) return std::nullopt;
    v = trim(v);
    double metres = 0.0;
    // The unit word runs up to the next digit, blank or quote.
    std::size_t n = 0;
    while (n < v.size() && std::isalpha(static_cast<unsigned char>(v[n]))) ++n;
    std::string unit = lower(v.substr(0, n));
    if (unit.empty() && !v.empty() && v[0] == '\'') unit = "ft", n = 1;
    if (unit.empty() && !v.empty() && v[0] == '"') unit = "in", n = 1;
    v.remove_prefix(n);
    v = trim(v);
    if (unit.empty() || unit == "m" || unit == "meter" || unit == "meters" || unit == "metre" || unit == "metres") {
        metres = *value;
    } else if (unit == "cm") {
        metres = *value / 100.0;
    } else if (unit == "ft" || unit == "feet" || unit == "foot") {
        metres = *value * 0.3048;
        if (!v.empty()) { // 12'6" or 12 ft 6 in
            auto inches = take_number(v);
            if (!inches) return std::nullopt;
            v = trim(v);
            std::size_t m = 0;
            while (m < v.size() && (std::isalpha(static_cast<unsigned char>(v[m])) || v[m] == '"')) ++m;
            const std::string iu = lower(v.substr(0, m));
            if (iu != "\"" && iu != "in" && iu != "inch" && iu != "inches") return std::nullopt;
            v.remove_prefix(m);
            metres += *inches * 0.0254;
        }
    } else if (unit == "in" || unit == "inch" || unit == "inches") {
        metres = *value * 0.0254;
    } else {
        return std::nullopt;
    }
    if (!trim(v).empty()) return std::nullopt;
    if (!(metres > 0.0) || metres > 200.0 || !std::isfinite(metres)) return std::nullopt;
    return metres;
}

std::vector<std::string_view> split_lanes(std::string_view v) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    while (true) {
        const auto bar = v.find('|', start);
        out.push_back(trim(v.substr(start, bar == std::string_view::npos ? std::string_view::npos : bar - start)));
        if (bar == std::string_view::npos) break;
        start = bar + 1;
    }
    return out;
}

} // namespace lanemap::gen
