#include "lanemap/generator/generate.hpp"
#include "lanemap/generator/keep_edits.hpp"

#include "lanemap/generator/highway_defaults.hpp"
#include "lanemap/generator/lanes.hpp"
#include "lanemap/generator/network.hpp"
#include "lanemap/generator/symbols.hpp"
#include "feature_handler.hpp"
#include "road_handler.hpp"
#include "lanemap/map/accuracy.hpp"
#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/output_guard.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/geopackage.hpp"
#include "lanemap/map/layout_json.hpp"
#include "lanemap/map/merge.hpp"
#include "lanemap/map/meta_values.hpp"
#include "lanemap/map/store.hpp"

#include <osmium/index/map/all.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/thread/pool.hpp>
#include <osmium/util/progress_bar.hpp>
#include <osmium/visitor.hpp>

#include <algorithm>
#include <chrono>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <thread>
#include <unordered_set>
#include <unistd.h>

namespace lanemap::gen {
namespace {

/// The process's resident memory (or, with "VmHWM:", its peak) in MB, from /proc; 0 where unknown.
long resident_mb(const char* key = "VmRSS:") {
    std::FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return 0;
    char line[256];
    long kb = 0;
    const std::size_t n = std::strlen(key);
    while (std::fgets(line, sizeof line, f))
        if (std::strncmp(line, key, n) == 0) kb = std::atol(line + n);
    std::fclose(f);
    return kb / 1024;
}

constexpr const char* kRoadNodesIndex = "road_nodes";

using IndexFactory = osmium::index::MapFactory<osmium::unsigned_object_id_type, osmium::Location>;

/// The FILE of "TYPE,FILE", or empty.
std::string index_file(const std::string& spec) {
    const auto comma = spec.find(',');
    return comma == std::string::npos ? std::string{} : spec.substr(comma + 1);
}

/// InputError unless --index names a type there is (the message lists them).
void check_index(const std::string& spec) {
    const std::string type = spec.substr(0, spec.find(','));
    if (type == kRoadNodesIndex) {
        if (spec != type) throw InputError("--index '" + spec + "': road_nodes is in memory and takes no FILE");
        return;
    }
    const auto types = node_location_indexes();
    if (std::find(types.begin(), types.end(), type) != types.end()) return;
    std::string list;
    for (const auto& t : types) list += (list.empty() ? "" : ", ") + t;
    throw InputError("--index '" + spec + "' is not a node-location index (" + list + ")");
}

/// The index --index names.
std::unique_ptr<osmium::index::map::Map<osmium::unsigned_object_id_type, osmium::Location>> make_index(const std::string& spec) {
    check_index(spec);
    try {
        return IndexFactory::instance().create_map(spec);
    } catch (const std::exception& e) {
        throw InputError("--index '" + spec + "': " + e.what());
    }
}

} // namespace

std::vector<std::string> node_location_indexes() {
    auto types = IndexFactory::instance().map_types();
    types.push_back(kRoadNodesIndex);
    std::sort(types.begin(), types.end());
    return types;
}

GenerateSummary generate(const GenerateOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    // LANEMAP_TIMING=1: phase times and resident memory on stderr (nothing is measured otherwise).
    const bool timing = std::getenv("LANEMAP_TIMING") != nullptr;
#if defined(__GLIBC__)
    // One malloc arena: the network's pieces are built on every core and freed on the main thread,
    // and with an arena per thread the freed memory stays resident in the workers' arenas (64 copies
    // of Liechtenstein: peak 906 MB against 822 MB; no measurable time).
    mallopt(M_ARENA_MAX, 1);
#endif
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(opt.input, ec)) throw InputError("input '" + opt.input + "' does not exist");
    if (fs::is_directory(opt.input, ec)) throw InputError("input '" + opt.input + "' is a directory");
    if (opt.output.empty()) throw InputError("no output given (-o MAP.sqlite)");
    refuse_output_over_input(opt.output, {opt.input});
    if (fs::exists(opt.output, ec) && !opt.overwrite) {
        throw InputError("output '" + opt.output + "' exists (use --overwrite to replace it)");
    }
    if (const std::string f = index_file(opt.index); !f.empty()) {
        // The index file is lanemap's to write and remove: never one that is there.
        if (fs::exists(f, ec)) throw InputError("--index file '" + f + "' exists (name a new file; it is removed afterwards)");
        refuse_output_over_input(f, {opt.input, opt.output});
    }
    if (!opt.index.empty()) check_index(opt.index);
    if (!opt.keep_edits.empty() && !fs::is_regular_file(opt.keep_edits, ec)) throw InputError("--keep-edits map '" + opt.keep_edits + "' does not exist");
    // --keep-edits may name the output itself: it is read before the new map replaces it.
    if (const std::string& o = opt.output; o.size() > 5 && o.compare(o.size() - 5, 5, ".gpkg") == 0) {
        // A GeoPackage: the map is made in SpatiaLite (a temporary), then written through GDAL under
        // the output's temporary name and renamed into place.
        AtomicFile gpkg(o);
        GenerateOptions spatialite = opt;
        spatialite.output = (fs::temp_directory_path() / ("lanemap-generate-" + std::to_string(::getpid()) + ".sqlite")).string();
        spatialite.overwrite = true;
        struct Remove {
            std::string path;
            ~Remove() {
                std::error_code e;
                fs::remove(path, e);
            }
        } remove{spatialite.output};
        GenerateSummary s = generate(spatialite);
        write_geopackage(Store::open(spatialite.output), gpkg.temp_path());
        gpkg.commit();
        s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return s;
    }

    GenerateSummary sum;
    AtomicFile out(opt.output);
    // Faults while the extract is read (libosmium's and protozero's decoding errors, an id out of
    // range, a file that cannot be read) are the input's: exit 1. Afterwards only lanemap's own errors
    // are; anything else is an internal fault (exit 2), not a bad input.
    bool reading = true;
    try {
        osmium::io::File file(opt.input);
        // --threads: the reader decodes on a pool of that size (libosmium's default pool otherwise).
        std::optional<osmium::thread::Pool> pool;
        if (opt.threads > 0) pool.emplace(opt.threads);
        const auto reader_ptr = open_reader(file, osmium::osm_entity_bits::node | osmium::osm_entity_bits::way, pool ? &*pool : nullptr);
        osmium::io::Reader& reader = *reader_ptr;
        const auto header = reader.header();

        std::optional<Box> clip;
        if (opt.clip) {
            if (opt.bbox) {
                clip = opt.bbox;
            } else if (header.box().valid()) {
                const auto hb = header.box();
                clip = Box{hb.bottom_left().lon(), hb.bottom_left().lat(), hb.top_right().lon(), hb.top_right().lat()};
            }
        }
        sum.clip = clip;

        // The empty map (SpatiaLite metadata, migrations) is made on the other core while the file is read.
        std::optional<Store> store;
        std::exception_ptr store_error;
        double create_ms = 0;
        auto create_store = [&] {
            try {
                const auto c0 = std::chrono::steady_clock::now();
                store.emplace(Store::create(out.temp_path()));
                store->set_bulk_mode();
                create_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0).count();
            } catch (...) {
                store_error = std::current_exception();
            }
        };
        // Made on the other core while the file is read; with --threads 1, first, on this one.
        std::thread creator;
        if (opt.threads == 1) create_store();
        else creator = std::thread(create_store);
        struct Joiner {
            std::thread& t;
            ~Joiner() {
                if (t.joinable()) t.join();
            }
        } joiner{creator};

        std::vector<WayInput> ways;
        FeatureHandler features(opt.junctions && opt.surface);
        {
            RoadHandler roads(opt, clip, sum, ways);
            auto read_all = [&](auto& locations) {
                locations.ignore_errors(); // missing nodes become a counted warning per way
                osmium::ProgressBar progress(reader.file_size(), opt.progress);
                while (osmium::memory::Buffer buffer = reader.read()) {
                    progress.update(reader.offset());
                    osmium::apply(buffer, locations, roads, features);
                }
                progress.done();
                reader.close();
            };
            if (opt.index == kRoadNodesIndex) {
                // Two passes: the roads' node ids first, then their locations only.
                RoadNodeLocations locations(road_node_ids(opt.input, opt.include_service, pool ? &*pool : nullptr), opt.include_service);
                read_all(locations);
            } else if (opt.index.empty() || opt.index == "flex_mem") {
                LocationIndex index; // the concrete type: no virtual call per node
                LocationHandler locations(index);
                read_all(locations);
            } else {
                using AnyIndex = osmium::index::map::Map<osmium::unsigned_object_id_type, osmium::Location>;
                std::unique_ptr<AnyIndex> index = make_index(opt.index);
                struct RemoveFile {
                    std::string path;
                    ~RemoveFile() {
                        std::error_code e;
                        if (!path.empty()) fs::remove(path, e);
                    }
                } remove_index{index_file(opt.index)};
                osmium::handler::NodeLocationsForWays<AnyIndex> locations(*index);
                read_all(locations);
            }
        }
        reading = false;

        const auto t_read = std::chrono::steady_clock::now();
        const long rss_read = timing ? resident_mb() : 0;
        NetworkOptions nopt;
        nopt.junctions = opt.junctions;
        nopt.threads = opt.threads;
        BuiltNetwork net = build_network(ways, nopt, sum.warnings);
        sum.tapers = net.tapers;
        sum.smooth_joins = net.smooth_joins;
        sum.through_borders = net.through_borders;
        sum.gores = net.gores;
        sum.carriageway_splits = net.carriageway_splits;
        sum.lane_splits = net.lane_splits;
        const auto t_graph = std::chrono::steady_clock::now();
        auto transverse = opt.junctions && opt.surface ? place_transverse(ways, net, features.take(ways), TransverseOptions{}, sum.transverse)
                                        : std::vector<PlacedTransverse>{};
        const auto t_across = std::chrono::steady_clock::now();
        auto symbols = opt.junctions && opt.surface ? place_symbols(net, transverse, SymbolOptions{}, sum.symbols) : std::vector<PlacedSymbol>{};
        const auto t_symbols = std::chrono::steady_clock::now();

        // The ways are drawn: all but their tags (written with each piece) goes back
        // before the map's pages fill the cache.
        for (auto& w : ways) {
            std::vector<std::int64_t>().swap(w.nodes);
            std::vector<LonLat>().swap(w.coords);
            w.proto.layout = LaneLayout{};
        }
        const auto t_net = std::chrono::steady_clock::now();
        const long rss_net = timing ? resident_mb() : 0;
        if (creator.joinable()) creator.join();
        if (store_error) std::rethrow_exception(store_error);
        Transaction tx(*store);
        store->suspend_spatial_indexes();
        std::vector<std::int64_t> junction_ids;
        for (auto& j : net.junctions) junction_ids.push_back(store->insert_junction(j));
        sum.junctions = static_cast<std::int64_t>(net.junctions.size());
        std::unordered_set<std::int64_t> used_ways;
        for (std::size_t i = 0; i < net.roads.size(); ++i) {
            auto& b = net.roads[i];
            if (net.road_junction[i] >= 0) b.road.junction_id = junction_ids[net.road_junction[i]];
            b.road.tags_json = ways[b.way].proto.tags_json;
            store->insert_road(b.road);
            used_ways.insert(b.road.osm_way_id);
            ++sum.roads_written;
            for (auto& m : b.markings) {
                m.road_id = b.road.id;
                store->insert_marking(m);
                ++sum.markings_written;
            }
            // Written: only the row id is needed from here on (the lines across the road and the
            // symbols name their road by it), so the rest goes as the map's pages come in.
            std::vector<Marking>().swap(b.markings);
            std::string().swap(b.road.tags_json);
            std::vector<LonLat>().swap(b.road.geometry);
            b.road.layout = LaneLayout{};
        }
        sum.roads_used = static_cast<std::int64_t>(used_ways.size());
        for (auto& t : transverse) {
            t.marking.road_id = net.roads[t.road].road.id;
            store->insert_transverse(t.marking);
        }
        for (auto& y : symbols) {
            y.symbol.road_id = net.roads[y.road].road.id;
            store->insert_symbol(y.symbol);
        }

        std::string stamp = header.get("osmosis_replication_timestamp");
        if (stamp.empty()) stamp = header.get("timestamp");
        if (stamp.empty()) {
            const auto mtime = fs::last_write_time(opt.input);
            const auto sys = std::chrono::file_clock::to_sys(mtime);
            stamp = iso_utc(std::chrono::system_clock::to_time_t(sys));
        }
        store->set_meta("source_file", opt.source_name.empty() ? fs::path(opt.input).filename().string() : opt.source_name);
        store->set_meta("source_timestamp", stamp);
        store->set_meta("driving_side", std::string(to_string(opt.driving_side)));
        if (opt.paint) store->set_meta("country", opt.paint->country);
        store->set_meta("generator", "lanemap generate");
        store->set_meta("generator_version", library_version());
        store->set_meta("created_at", iso_utc(std::time(nullptr)));
        write_credit(opt.credit, *store);
        write_accuracy(LineAccuracy::osm(), *store);
        store->set_meta("include_service", opt.include_service ? "yes" : "no");
        store->set_meta("junction_areas", opt.junctions ? "yes" : "no");
        if (clip) store->set_meta("clip_bbox", box_text(*clip));
        if (opt.region) store->set_meta(kRegionCoreKey, exact_box_text(*opt.region));
        const auto t_rows = std::chrono::steady_clock::now();
        const long rss_rows = timing ? resident_mb() : 0;
        store->restore_spatial_indexes();
        sum.successor_links = store->rebuild_successors();
        tx.commit();
        if (!opt.keep_edits.empty()) {
            const Store from = Store::open(opt.keep_edits, Store::Mode::read_only);
            const auto kept = apply_kept_edits(*store, from);
            sum.edits_applied = kept.applied;
            sum.edits_unplaced = kept.unplaced;
        }
        if (timing) {
            const auto t_end = std::chrono::steady_clock::now();
            auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
            std::fprintf(stderr, "timing: read %.0f ms, network %.0f ms (paint across %.0f ms, symbols %.0f ms), rows %.0f ms, index+commit %.0f ms\n",
                         ms(t0, t_read), ms(t_read, t_net), ms(t_graph, t_across), ms(t_across, t_symbols), ms(t_net, t_rows), ms(t_rows, t_end));
            std::fprintf(stderr, "the empty map: %.0f ms (beside the read; before it with --threads 1)\n", create_ms);
            std::fprintf(stderr, "memory: resident after read %ld MB, network %ld MB, rows %ld MB, end %ld MB; peak %ld MB\n", rss_read, rss_net, rss_rows, resident_mb(),
                         resident_mb("VmHWM:"));
        }
    } catch (const lanemap::Error&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        if (!reading) throw;
        throw InputError("cannot read '" + opt.input + "': " + e.what());
    }
    out.commit();
    sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return sum;
}

} // namespace lanemap::gen
