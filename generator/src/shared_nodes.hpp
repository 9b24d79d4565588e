#pragma once
// Node ids for the ways an export writes (OSM XML, Lanelet2): vertices at the same written position are
// one node, as OSM wants them (JOSM's validator flags coincident nodes as "duplicated nodes"), and a
// marking's last vertex is its successor's first (the map's marking_successors), even where the two
// lie apart below the written precision. A line that runs on is then one connected line in JOSM, and
// lanelets whose bounds run on are connected lanelets in Lanelet2.
#include "lanemap/map/model.hpp"
#include "lanemap/map/store.hpp"

#include <cstdint>
#include <unordered_map>
#include <utility>

namespace lanemap::gen {

class SharedNodes {
public:
    /// @param decimals  the decimals of the written coordinates (7 for OSM XML: 1.1 cm; 9 for Lanelet2)
    /// @param next_id   the export's id counter, counting down from -1 (JOSM's new objects); shared
    ///                  with the ways and relations where the format numbers them together
    SharedNodes(int decimals, std::int64_t& next_id);

    /// Makes the vertices at `a` and `b` one node (a marking's last point and its successor's first).
    /// Call before the first at() of either.
    void join(LonLat a, LonLat b);

    struct Node {
        std::int64_t id;
        bool is_new; ///< first use: the node is to be written (at the position given)
    };
    /// join()s each marking's last vertex to its successors' first (Store::successors), for the
    /// markings the export writes (by id; links to others are left out).
    void join_successors(const Store& store, const std::unordered_map<std::int64_t, const Marking*>& markings);

    /// The node of the vertex at `p`.
    Node at(LonLat p);

private:
    using Key = std::pair<std::int64_t, std::int64_t>;
    struct Hash {
        std::size_t operator()(const Key& k) const { return std::hash<std::int64_t>()(k.first * 1000003 + k.second); }
    };
    Key key(LonLat p) const;
    Key find(Key k);
    double scale_;
    std::int64_t& next_;
    std::unordered_map<Key, Key, Hash> parent_;
    std::unordered_map<Key, std::int64_t, Hash> ids_;
};

} // namespace lanemap::gen
