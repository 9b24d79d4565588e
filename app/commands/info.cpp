// lanemap info: counts, bounds and metadata of a map.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/map/store.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace lanemap::cli {
namespace {

class InfoCommand : public Command {
public:
    std::string name() const override { return "info"; }
    std::string synopsis() const override { return "MAP.sqlite [--json]"; }
    std::string description() const override { return "Print the counts, bounds and metadata of a map."; }
    std::vector<OptionSpec> options() const override { return {json_option("everything")}; }
    void setup(const Args& args) override {
        map_ = one_positional(args, "MAP.sqlite");
        json_ = args.has("json");
    }
    int run() override {
        const Store store = Store::open(map_);
        const auto c = store.counts();
        const auto b = store.bounds();
        const auto meta = store.all_meta();
        if (json_) {
            nlohmann::ordered_json j;
            j["file"] = map_;
            j["schema_version"] = store.schema_version();
            j["roads"] = c.roads;
            j["markings"] = c.markings;
            j["markings_by_marking"] = c.markings_by_kind;
            j["markings_by_style"] = c.markings_by_style;
            j["markings_by_paint"] = c.markings_by_paint;
            j["transverse_markings"] = c.transverse;
            j["transverse_by_kind"] = c.transverse_by_kind;
            j["surface_symbols"] = c.symbols;
            j["symbols_by_kind"] = c.symbols_by_kind;
            j["junctions"] = c.junctions;
            j["junctions_by_kind"] = c.junctions_by_kind;
            j["junctions_by_review"] = c.junctions_by_review;
            j["bounds"] = b.valid() ? nlohmann::ordered_json{b.min_lon, b.min_lat, b.max_lon, b.max_lat}
                                    : nlohmann::ordered_json(nullptr);
            j["meta"] = meta;
            std::cout << j.dump(2) << "\n";
            return 0;
        }
        std::printf("file:            %s\n", map_.c_str());
        std::printf("schema version:  %d\n", store.schema_version());
        std::printf("roads:           %lld\n", static_cast<long long>(c.roads));
        std::printf("markings:        %lld\n", static_cast<long long>(c.markings));
        for (const auto& [k, n] : c.markings_by_kind) std::printf("  marking=%-8s %lld\n", k.c_str(), static_cast<long long>(n));
        for (const auto& [k, n] : c.markings_by_style) std::printf("  style=%-12s %lld\n", k.c_str(), static_cast<long long>(n));
        for (const auto& [k, n] : c.markings_by_paint) std::printf("  paint=%-12s %lld\n", (k + " m").c_str(), static_cast<long long>(n));
        if (c.transverse) {
            std::printf("across the road: %lld\n", static_cast<long long>(c.transverse));
            for (const auto& [k, n] : c.transverse_by_kind) std::printf("  %-15s %lld\n", k.c_str(), static_cast<long long>(n));
        }
        if (c.symbols) {
            std::printf("symbols:         %lld\n", static_cast<long long>(c.symbols));
            for (const auto& [k, n] : c.symbols_by_kind) std::printf("  %-15s %lld\n", k.c_str(), static_cast<long long>(n));
        }
        std::printf("junctions:       %lld\n", static_cast<long long>(c.junctions));
        for (const auto& [k, n] : c.junctions_by_kind) std::printf("  kind=%-13s %lld\n", k.c_str(), static_cast<long long>(n));
        for (const auto& [k, n] : c.junctions_by_review) std::printf("  review=%-11s %lld\n", k.c_str(), static_cast<long long>(n));
        if (b.valid()) std::printf("bounds:          %.7f,%.7f,%.7f,%.7f\n", b.min_lon, b.min_lat, b.max_lon, b.max_lat);
        else std::printf("bounds:          (empty)\n");
        for (const auto& [k, v] : meta) std::printf("%-16s %s\n", (k + ":").c_str(), v.c_str());
        return 0;
    }

private:
    std::string map_;
    bool json_ = false;
};

} // namespace

std::unique_ptr<Command> make_info_command() { return std::make_unique<InfoCommand>(); }

} // namespace lanemap::cli
