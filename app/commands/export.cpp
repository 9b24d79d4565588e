// lanemap export: a map as OSM XML (JOSM) or GeoJSON.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/generator/export.hpp"
#include "lanemap/map/store.hpp"

#include <cstdio>
#include <filesystem>

namespace lanemap::cli {
namespace {

class ExportCommand : public Command {
public:
    std::string name() const override { return "export"; }
    std::string synopsis() const override { return "MAP.sqlite -o OUT.osm|OUT.lanelet2.osm|OUT.geojson [OPTIONS]"; }
    std::string description() const override {
        return "Export the marking lines of a map as OSM XML or RFC 7946 GeoJSON.\n\n"
               "The format follows the output's extension. OSM XML uses negative ids and upload='never',\n"
               "so JOSM opens it as new, unuploadable data; ways carry marking=*, style=* and the source\n"
               "way. GeoJSON features carry the same as properties.";
    }
    std::vector<OptionSpec> options() const override {
        return {output_option("OUT", "the file to write (.osm, .lanelet2.osm, .geojson or .json)"),
                {"roads", 0, "", "also export the OSM road centrelines"},
                {"junctions", 0, "", "also export the junction areas"},
                overwrite_option("OUT"),
                quiet_option()};
    }
    void setup(const Args& args) override {
        map_ = one_positional(args, "MAP.sqlite");
        opt_.output = required_output(args, "OUT.osm|OUT.geojson");
        opt_.format = gen::export_format_for(opt_.output);
        opt_.roads = args.has("roads");
        opt_.junctions = args.has("junctions");
        check_output(opt_.output, args, {map_});
        quiet_ = args.has("quiet");
    }
    int run() override {
        const Store store = Store::open(map_);
        const auto s = gen::export_map(store, opt_);
        if (!quiet_) {
            std::fprintf(stderr, "lanemap: %s: %lld markings, %lld roads, %lld junctions\n", opt_.output.c_str(),
                         static_cast<long long>(s.markings), static_cast<long long>(s.roads),
                         static_cast<long long>(s.junctions));
            if (s.transverse) {
                std::fprintf(stderr, "lanemap: %s: %lld stop lines, give-way lines and crossings\n", opt_.output.c_str(),
                             static_cast<long long>(s.transverse));
            }
            if (s.symbols) {
                std::fprintf(stderr, "lanemap: %s: %lld turn arrows and lane symbols\n", opt_.output.c_str(),
                             static_cast<long long>(s.symbols));
            }
            if (s.regulatory_elements) {
                std::fprintf(stderr, "lanemap: %s: %lld regulatory elements (traffic lights and signs with their stop lines)\n",
                             opt_.output.c_str(), static_cast<long long>(s.regulatory_elements));
            }
        }
        return 0;
    }

private:
    std::string map_;
    gen::ExportOptions opt_;
    bool quiet_ = false;
};

} // namespace

std::unique_ptr<Command> make_export_command() { return std::make_unique<ExportCommand>(); }

} // namespace lanemap::cli
