#include "shared_nodes.hpp"

#include <cmath>

namespace lanemap::gen {

SharedNodes::SharedNodes(int decimals, std::int64_t& next_id) : scale_(std::pow(10.0, decimals)), next_(next_id) {}

SharedNodes::Key SharedNodes::key(LonLat p) const { return {std::llround(p.lat * scale_), std::llround(p.lon * scale_)}; }

SharedNodes::Key SharedNodes::find(Key k) {
    // Path halving over the joined positions; a position never joined is its own root.
    for (auto it = parent_.find(k); it != parent_.end() && it->second != k; it = parent_.find(k)) {
        const auto up = parent_.find(it->second);
        if (up != parent_.end()) it->second = up->second;
        k = it->second;
    }
    return k;
}

void SharedNodes::join(LonLat a, LonLat b) {
    Key ra = find(key(a)), rb = find(key(b));
    if (ra == rb) return;
    if (rb < ra) std::swap(ra, rb);
    parent_.emplace(ra, ra);
    parent_[rb] = ra;
}

void SharedNodes::join_successors(const Store& store, const std::unordered_map<std::int64_t, const Marking*>& markings) {
    for (const auto& [from, to] : store.successors()) {
        const auto a = markings.find(from), b = markings.find(to);
        if (a != markings.end() && b != markings.end() && !a->second->geometry.empty() && !b->second->geometry.empty())
            join(a->second->geometry.back(), b->second->geometry.front());
    }
}

SharedNodes::Node SharedNodes::at(LonLat p) {
    const Key root = find(key(p));
    const auto [it, fresh] = ids_.try_emplace(root, 0);
    if (fresh) it->second = next_--;
    return {it->second, fresh};
}

} // namespace lanemap::gen
