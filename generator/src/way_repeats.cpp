#include "lanemap/generator/way_repeats.hpp"

#include <algorithm>
#include <unordered_set>
#include <utility>

namespace lanemap::gen {
namespace {

/// Whether any node id appears twice, other than a ring's closing node: without that no segment can
/// repeat, and the way is taken as it is (nearly every way).
bool has_repeated_node(const std::vector<std::int64_t>& nodes) {
    std::size_t n = nodes.size();
    if (n > 1 && nodes.front() == nodes.back()) --n; // the ring's closing node
    std::vector<std::int64_t> ids(nodes.begin(), nodes.begin() + static_cast<std::ptrdiff_t>(n));
    std::sort(ids.begin(), ids.end());
    return std::adjacent_find(ids.begin(), ids.end()) != ids.end();
}

struct PairHash {
    std::size_t operator()(const std::pair<std::int64_t, std::int64_t>& p) const noexcept {
        const auto a = static_cast<std::uint64_t>(p.first), b = static_cast<std::uint64_t>(p.second);
        return static_cast<std::size_t>(a * 0x9E3779B97F4A7C15ull ^ (b + 0x7F4A7C159E3779B9ull + (a << 6) + (a >> 2)));
    }
};

} // namespace

RepeatedSegments drop_repeated_segments(const std::vector<std::int64_t>& nodes, const std::vector<LonLat>& coords) {
    RepeatedSegments out;
    if (nodes.size() != coords.size() || nodes.size() < 2) return out;
    if (!has_repeated_node(nodes)) {
        out.pieces.push_back(WayPiece{nodes, coords});
        return out;
    }
    std::unordered_set<std::pair<std::int64_t, std::int64_t>, PairHash> seen;
    WayPiece cur;
    auto flush = [&] {
        if (cur.nodes.size() >= 2) out.pieces.push_back(std::move(cur));
        cur = WayPiece{};
    };
    for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
        const std::int64_t a = nodes[i], b = nodes[i + 1];
        if (a == b) continue; // the same node twice in a row: no segment
        if (!seen.insert({std::min(a, b), std::max(a, b)}).second) {
            if (out.dropped++ == 0) out.first_from = a, out.first_to = b;
            flush();
            continue;
        }
        if (cur.nodes.empty()) cur.nodes.push_back(a), cur.coords.push_back(coords[i]);
        cur.nodes.push_back(b), cur.coords.push_back(coords[i + 1]);
    }
    flush();
    return out;
}

} // namespace lanemap::gen
