// lanemap tiles: the markings as vector tiles (MBTiles) for in-car use.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/generator/tiles_export.hpp"
#include "lanemap/map/store.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

namespace lanemap::cli {
namespace {

class TilesCommand : public Command {
public:
    std::string name() const override { return "tiles"; }
    std::string synopsis() const override { return "MAP.sqlite -o MAP.mbtiles [--zoom Z] [OPTIONS]"; }
    std::string description() const override {
        return "Export the marking lines as Mapbox Vector Tiles in an MBTiles file.\n\n"
               "One zoom level (default 15), an extent of 2^17 units a tile (under 1 cm), lines cut exactly\n"
               "at tile edges, gzip-compressed tiles, the MBTiles metadata (bounds, format, attribution).\n"
               "GDAL reads the file (ogrinfo MAP.mbtiles).";
    }
    std::vector<OptionSpec> options() const override {
        return {output_option("MAP.mbtiles", "the file to write"),
                {"zoom", 'z', "Z", "tile zoom level, 10..20 (default 15)"},
                overwrite_option("MAP.mbtiles"),
                quiet_option(),
                json_option("the summary")};
    }
    void setup(const Args& args) override {
        map_ = one_positional(args, "MAP.sqlite");
        opt_.output = required_output(args, "MAP.mbtiles");
        if (auto z = args.get("zoom")) opt_.zoom = static_cast<int>(parse_integer(*z, "--zoom", 10, 20));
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
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr, "lanemap: %s: %lld tiles, %lld line pieces, %.0f bytes of tiles for %.1f km of road (%.0f B/km)\n",
                         opt_.output.c_str(), static_cast<long long>(s.tiles), static_cast<long long>(s.features),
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
