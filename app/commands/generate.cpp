// lanemap generate: OSM extract -> SpatiaLite lane-marking map.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/generator/generate.hpp"
#include "lanemap/generator/vector_import.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace lanemap::cli {
namespace {

class GenerateCommand : public Command {
public:
    std::string name() const override { return "generate"; }
    std::string synopsis() const override { return "INPUT -o MAP.sqlite|MAP.gpkg [OPTIONS]"; }
    std::string description() const override {
        return "Generate lane markings from an OSM extract into a SpatiaLite map.\n\n"
               "INPUT is any file libosmium reads (.osm.pbf, .osm, .osm.bz2, .osm.gz, .opl). Each drivable\n"
               "road gets lanes+1 marking lines (marking=middle|border, with a style). Output is written\n"
               "to a temporary file and renamed into place only when complete. By default the map is cut\n"
               "to the extract's bounds from the file header. -o MAP.gpkg writes a GeoPackage (GDAL's\n"
               "vector format) instead, which every lanemap command reads as it reads the SpatiaLite map.\n\n"
               "INPUT may also be a GDAL vector source of road centrelines (GeoJSON, GeoPackage, Shapefile):\n"
               "--field maps attribute fields to OSM tags (e.g. --field lane_number=lanes --field\n"
               "'road_type=highway:5=residential'), --tag sets defaults (e.g. --tag highway=residential),\n"
               "--attribution and --license the source's credit (the map is not OpenStreetMap's then).\n"
               "--keep-edits FROM.sqlite re-applies the hand edits recorded in FROM and reports those that\n"
               "could not be placed.";
    }
    std::vector<OptionSpec> options() const override {
        return {output_option("MAP.sqlite", "the map to write (required; .gpkg for a GeoPackage)"),
                driving_side_option(),
                country_option(),
                {"bbox", 0, "MINLON,MINLAT,MAXLON,MAXLAT", "cut the map to this box instead of the header bounds"},
                {"region", 0, "MINLON,MINLAT,MAXLON,MAXLAT", "this map is one region of a larger run: its core box, recorded for lanemap merge (deploy/README.md)"},
                {"no-clip", 0, "", "keep whole ways, also beyond the bounds"},
                {"service", 0, "", "include highway=service"},
                {"no-junctions", 0, "", "draw every way on its own: no road graph, no junction areas"},
                {"lines-only", 0, "", "the lane lines only: no stop lines, crossings, turn arrows or lane symbols"},
                {"threads", 0, "N", "threads to use (decoding, junctions, lines; default: the machine's cores); the map is the same for any N"},
                {"index", 0, "TYPE[,FILE]", "the node-location index: flex_mem (default, in memory), road_nodes (the roads' nodes only: the ways read first, then the file again), sparse_file_array (on disk, for an extract whose nodes do not fit), dense_file_array (the planet: sized by the largest node id), ... (libosmium's); FILE a new file, removed afterwards"},
                {"keep-edits", 0, "FROM.sqlite", "re-apply the hand edits recorded in FROM (the editor's) onto the new map"},
                {"field", 0, "FIELD=TAG[:V=W,...]", "GDAL vector input: an attribute field as a tag", true},
                {"tag", 0, "K=V", "GDAL vector input: a tag on every road unless a field sets it", true},
                {"attribution", 0, "TEXT", "GDAL vector input: the source's credit line, shown with the map and its exports"},
                {"license", 0, "TEXT", "GDAL vector input: the source's licence, kept in the map's meta"},
                overwrite_option("MAP.sqlite"),
                quiet_option(),
                json_option("the summary")};
    }
    void setup(const Args& args) override {
        opt_.input = one_positional(args, "INPUT");
        opt_.output = required_output(args, "MAP.sqlite");
        opt_.paint = parse_country(args, opt_.driving_side);
        if (auto b = args.get("bbox")) opt_.bbox = parse_bbox(*b);
        if (auto b = args.get("region")) opt_.region = parse_bbox(*b, "--region");
        if (args.has("no-clip") && opt_.bbox) throw UsageError("--bbox and --no-clip exclude each other");
        opt_.clip = !args.has("no-clip");
        opt_.include_service = args.has("service");
        opt_.junctions = !args.has("no-junctions");
        opt_.surface = !args.has("lines-only");
        if (const auto t = args.get("threads")) opt_.threads = static_cast<int>(parse_integer(*t, "--threads", 1, 256));
        if (const auto i = args.get("index")) opt_.index = *i;
        opt_.keep_edits = args.get("keep-edits").value_or("");
        for (const auto& f : args.all("field")) fields_.push_back(gen::parse_field_mapping(f));
        for (const auto& t : args.all("tag")) {
            const auto eq = t.find('=');
            if (eq == std::string::npos || eq == 0) throw UsageError("--tag '" + t + "' is not K=V");
            tags_[t.substr(0, eq)] = t.substr(eq + 1);
        }
        attribution_ = args.get("attribution").value_or("");
        license_ = args.get("license").value_or("");
        opt_.overwrite = args.has("overwrite");
        opt_.progress = show_progress(args);
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        // Not an OSM file: road centrelines from a GDAL vector source, through a temporary OSM file.
        std::string temp_osm;
        struct Remove {
            std::string& p;
            ~Remove() {
                if (!p.empty()) std::remove(p.c_str());
            }
        } remove{temp_osm};
        gen::GenerateOptions run_opt = opt_;
        if (!gen::is_osm_file(opt_.input) && std::filesystem::is_regular_file(opt_.input)) {
            const auto out_dir = std::filesystem::absolute(opt_.output).parent_path();
            temp_osm = (out_dir / ("." + std::filesystem::path(opt_.output).filename().string() + ".vector-" + std::to_string(::getpid()) + ".osm")).string();
            gen::vector_to_osm(opt_.input, fields_, tags_, temp_osm);
            run_opt.input = temp_osm;
            run_opt.clip = false;
            // Not OpenStreetMap's data: the source's own credit and licence (what the user says of it).
            const std::string name = std::filesystem::path(opt_.input).filename().string();
            run_opt.source_name = name;
            run_opt.credit = {attribution_.empty() ? "road centrelines from " + name : attribution_,
                              license_.empty() ? "the source's own (not stated; give it with --license)" : license_};
        } else if (!attribution_.empty() || !license_.empty()) {
            throw UsageError("--attribution and --license are for GDAL vector input; an OSM extract is OpenStreetMap's (ODbL)");
        }
        const auto s = gen::generate(run_opt);
        if (json_) {
            nlohmann::ordered_json j{{"output", opt_.output},       {"ways_read", s.ways_read},
                                     {"highways", s.highways},      {"roads_used", s.roads_used},
                                     {"roads_written", s.roads_written}, {"markings_written", s.markings_written},
                                     {"successor_links", s.successor_links},
                                     {"outside_bounds", s.outside_bounds}, {"junctions", s.junctions},
                                     {"tapers", s.tapers}, {"smooth_joins", s.smooth_joins},
                                     {"through_borders", s.through_borders}, {"gores", s.gores}, {"carriageway_splits", s.carriageway_splits},
                                     {"lane_splits", s.lane_splits}, {"seconds", s.seconds}};
            const auto& t = s.transverse;
            j["transverse"] = {{"stop_lines", t.stop_lines}, {"give_way_lines", t.give_way_lines}, {"crossings", t.crossings},
                               {"unmarked_crossings", t.unmarked_crossings}, {"off_road", t.off_road},
                               {"no_room", t.no_room}, {"merged", t.merged}};
            const auto& y = s.symbols;
            j["symbols"] = {{"arrows", y.arrows}, {"bus", y.bus}, {"bicycle", y.bicycle}, {"arrows_without_room", y.no_room}};
            j["warnings"] = s.warnings.by_kind;
            if (!opt_.keep_edits.empty()) j["edits"] = {{"applied", s.edits_applied}, {"unplaced", s.edits_unplaced}};
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr,
                         "lanemap: %s: %lld ways read, %lld drivable, %lld roads used (%lld rows), "
                         "%lld markings written in %.2f s\n",
                         opt_.output.c_str(), static_cast<long long>(s.ways_read), static_cast<long long>(s.highways),
                         static_cast<long long>(s.roads_used), static_cast<long long>(s.roads_written),
                         static_cast<long long>(s.markings_written), s.seconds);
            std::fprintf(stderr, "lanemap: %lld junctions, %lld way splits joined, %lld tapers, %lld far borders kept, %lld gores, %lld carriageway splits, %lld lane splits\n",
                         static_cast<long long>(s.junctions), static_cast<long long>(s.smooth_joins),
                         static_cast<long long>(s.tapers), static_cast<long long>(s.through_borders), static_cast<long long>(s.gores),
                         static_cast<long long>(s.carriageway_splits), static_cast<long long>(s.lane_splits));
            if (const auto& t = s.transverse; t.stop_lines + t.give_way_lines + t.crossings + t.unmarked_crossings > 0) {
                std::fprintf(stderr, "lanemap: %lld stop lines, %lld give-way lines, %lld crossings (%lld unmarked crossings left out)\n",
                             static_cast<long long>(t.stop_lines), static_cast<long long>(t.give_way_lines),
                             static_cast<long long>(t.crossings), static_cast<long long>(t.unmarked_crossings));
            }
            if (const auto& y = s.symbols; y.arrows + y.bus + y.bicycle + y.no_room > 0) {
                std::fprintf(stderr, "lanemap: %lld turn arrows (%lld without room), %lld bus lane and %lld cycle lane symbols\n",
                             static_cast<long long>(y.arrows), static_cast<long long>(y.no_room), static_cast<long long>(y.bus),
                             static_cast<long long>(y.bicycle));
            }
            if (s.outside_bounds) {
                std::fprintf(stderr, "lanemap: %lld ways outside the bounds skipped\n",
                             static_cast<long long>(s.outside_bounds));
            }
            for (const auto& [kind, n] : s.warnings.by_kind) {
                std::fprintf(stderr, "lanemap: warning: %lld x %s\n", static_cast<long long>(n), kind.c_str());
            }
        }
        // Edits that could not be placed are always reported: someone's hand work is at stake.
        if (!opt_.keep_edits.empty() && !json_) {
            std::fprintf(stderr, "lanemap: %d hand edits re-applied from %s, %zu could not be placed\n", s.edits_applied, opt_.keep_edits.c_str(),
                         s.edits_unplaced.size());
            for (const auto& u : s.edits_unplaced) std::fprintf(stderr, "lanemap: warning: edit not placed: %s\n", u.c_str());
        }
        return 0;
    }

private:
    gen::GenerateOptions opt_;
    std::vector<gen::FieldMapping> fields_;
    std::map<std::string, std::string> tags_;
    std::string attribution_, license_;
    bool quiet_ = false;
    bool json_ = false;
};

} // namespace

std::unique_ptr<Command> make_generate_command() { return std::make_unique<GenerateCommand>(); }

} // namespace lanemap::cli
