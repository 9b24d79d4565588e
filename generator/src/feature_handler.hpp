#pragma once
// What `lanemap generate` takes from an extract for the paint across roads: the nodes that may carry
// it (stop and give-way signs, signals, crossings) and the nodes of footway=crossing ways, whose node
// on a road is a crossing even where the node itself is untagged. Private to the generator.
#include "lanemap/generator/network.hpp"
#include "lanemap/generator/transverse.hpp"

#include <osmium/handler.hpp>
#include <osmium/osm/node.hpp>
#include <osmium/osm/way.hpp>

#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace lanemap::gen {

class FeatureHandler : public osmium::handler::Handler {
public:
    /// A handler that reads nothing (generate --lines-only).
    explicit FeatureHandler(bool enabled = true) : enabled_(enabled) {}
    void node(const osmium::Node& n) {
        if (!enabled_ || !n.location().valid() || n.tags().empty()) return;
        // Most tagged nodes (addresses, shops, trees) have neither key: leave them before copying tags.
        if (!n.tags()["highway"] && !n.tags()["crossing"]) return;
        Tags t;
        for (const auto& tag : n.tags()) t.set(tag.key(), tag.value());
        if (!is_transverse_feature(t)) return;
        seen_.insert(n.id());
        nodes_.push_back({n.id(), {n.location().lon(), n.location().lat()}, std::move(t)});
    }

    void way(const osmium::Way& w) {
        if (!enabled_) return;
        const char* footway = w.tags()["footway"];
        const char* cycleway = w.tags()["cycleway"];
        const bool crossing = (footway && std::string_view(footway) == "crossing") ||
                              (cycleway && std::string_view(cycleway) == "crossing");
        if (!crossing) return;
        // The way's own crossing tags describe the crossing where it meets the road.
        Tags t;
        t.set("highway", "crossing");
        for (const char* key : {"crossing", "crossing:markings", "crossing_ref"}) {
            if (const char* v = w.tags()[key]) t.set(key, v);
        }
        for (const auto& n : w.nodes()) crossing_way_nodes_.emplace(n.ref(), t);
    }

    /// The feature nodes, with the road nodes of crossing ways that carry no crossing tags of their own.
    std::vector<FeatureNode> take(const std::vector<WayInput>& roads) {
        for (const auto& r : roads) {
            for (std::size_t i = 0; i < r.nodes.size(); ++i) {
                const auto it = crossing_way_nodes_.find(r.nodes[i]);
                if (it == crossing_way_nodes_.end() || seen_.count(r.nodes[i])) continue;
                seen_.insert(r.nodes[i]);
                nodes_.push_back({r.nodes[i], r.coords[i], it->second});
            }
        }
        return std::move(nodes_);
    }

private:
    std::vector<FeatureNode> nodes_;
    std::unordered_set<std::int64_t> seen_;
    std::unordered_map<std::int64_t, Tags> crossing_way_nodes_;
    bool enabled_ = true;
};

} // namespace lanemap::gen
