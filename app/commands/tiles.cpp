// lanemap tiles: the markings as vector tiles (MBTiles) for in-car use.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/generator/tiles_export.hpp"
#include "lanemap/map/store.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace lanemap::cli {
namespace {

class TilesCommand : public Command {
public:
    std::string name() const override { return "tiles"; }
    std::string synopsis() const override { return "MAP.sqlite -o MAP.mbtiles [--zoom Z] [--min-zoom Z] [OPTIONS]"; }
    std::string description() const override {
        return "Export the map as Mapbox Vector Tiles in an MBTiles file: layers markings, transverse (stop lines,\n"
               "give-way lines, crossings), symbols (turn arrows, bus and cycle lane symbols; points, zoom 14 up),\n"
               "roads and junctions.\n\n"
               "The car reads the top zoom (--zoom, default 15): an extent of 2^17 units a tile (under 1 cm),\n"
               "lines cut exactly at tile edges. Below it, down to --min-zoom (default 12), a pyramid for web\n"
               "maps: 4096 units a tile, lines simplified to half a unit, pieces under a pixel dropped, tiles\n"
               "over 500 KB simplified further. Tiles gzip-compressed; the MBTiles metadata (bounds, format,\n"
               "attribution, vector_layers). GDAL, MapLibre and @mapbox/vector-tile read the file. For the car\n"
               "alone: --min-zoom 15 --layers markings,transverse.";
    }
    std::vector<OptionSpec> options() const override {
        return {output_option("MAP.mbtiles", "the file to write"),
                {"zoom", 'z', "Z", "the full-precision zoom the car reads, 10..20 (default 15)"},
                {"min-zoom", 0, "Z", "the pyramid's lowest zoom, 0..Z (default 12; Z for one zoom only)"},
                {"layers", 0, "LIST", "layers to write, of markings,transverse,symbols,roads,junctions (default all; the car needs markings,transverse)"},
                overwrite_option("MAP.mbtiles"),
                quiet_option(),
                json_option("the summary")};
    }
    void setup(const Args& args) override {
        map_ = one_positional(args, "MAP.sqlite");
        opt_.output = required_output(args, "MAP.mbtiles");
        if (auto z = args.get("zoom")) opt_.zoom = static_cast<int>(parse_integer(*z, "--zoom", 10, 20));
        opt_.min_zoom = std::min(opt_.min_zoom, opt_.zoom);
        if (auto z = args.get("min-zoom")) opt_.min_zoom = static_cast<int>(parse_integer(*z, "--min-zoom", 0, opt_.zoom));
        if (auto l = args.get("layers")) {
            opt_.markings = opt_.transverse = opt_.symbols = opt_.roads = opt_.junctions = false;
            std::size_t at = 0;
            while (at <= l->size()) {
                const std::size_t comma = std::min(l->find(',', at), l->size());
                const std::string name = l->substr(at, comma - at);
                if (name == "markings") opt_.markings = true;
                else if (name == "transverse") opt_.transverse = true;
                else if (name == "symbols") opt_.symbols = true;
                else if (name == "roads") opt_.roads = true;
                else if (name == "junctions") opt_.junctions = true;
                else throw UsageError("--layers: '" + name + "' is not a layer (markings, transverse, symbols, roads, junctions)");
                at = comma + 1;
            }
        }
        check_output(opt_.output, args, {map_});
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        const Store store = Store::open(map_);
        const auto s = gen::export_tiles(store, opt_);
        const double size = static_cast<double>(std::filesystem::file_size(opt_.output));
        if (json_) {
            nlohmann::ordered_json j{{"output", opt_.output},  {"zoom", opt_.zoom},
                                     {"tiles", s.tiles},       {"features", s.features},
                                     {"tile_bytes", s.bytes},  {"file_bytes", size},
                                     {"road_km", s.road_km},   {"bytes_per_km", s.road_km > 0 ? s.bytes / s.road_km : 0.0}};
            j["min_zoom"] = opt_.min_zoom;
            for (const auto& [z, zs] : s.zooms)
                j["zooms"][std::to_string(z)] = {{"tiles", zs.tiles}, {"features", zs.features}, {"bytes", zs.bytes}, {"largest_tile_bytes", zs.largest}, {"over_limit", zs.over_limit}};
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr, "lanemap: %s: zooms %d-%d, %lld tiles, %lld pieces, %.0f bytes of tiles for %.1f km of road (%.0f B/km)\n",
                         opt_.output.c_str(), opt_.min_zoom, opt_.zoom, static_cast<long long>(s.tiles), static_cast<long long>(s.features),
                         static_cast<double>(s.bytes), s.road_km, s.road_km > 0 ? s.bytes / s.road_km : 0.0);
        }
        return 0;
    }

private:
    std::string map_;
    gen::TilesOptions opt_;
    bool quiet_ = false;
    bool json_ = false;
};

} // namespace

std::unique_ptr<Command> make_tiles_command() { return std::make_unique<TilesCommand>(); }

} // namespace lanemap::cli
