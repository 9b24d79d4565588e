#include "lanemap/generator/generate.hpp"

#include "lanemap/generator/highway_defaults.hpp"
#include "lanemap/generator/lanes.hpp"
#include "lanemap/generator/road_builder.hpp"
#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/store.hpp"

#include <osmium/handler.hpp>
#include <osmium/handler/node_locations_for_ways.hpp>
#include <osmium/index/map/flex_mem.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/util/progress_bar.hpp>
#include <osmium/visitor.hpp>

#include <chrono>
#include <ctime>
#include <filesystem>

namespace lanemap::gen {
namespace {

// flex_mem keeps a sparse index for extracts and switches to a dense array once the node ids are
// dense enough (country and planet files): the right choice for any size that fits in memory.
using LocationIndex = osmium::index::map::FlexMem<osmium::unsigned_object_id_type, osmium::Location>;
using LocationHandler = osmium::handler::NodeLocationsForWays<LocationIndex>;

class RoadHandler : public osmium::handler::Handler {
public:
    RoadHandler(Store& store, const GenerateOptions& opt, const std::optional<Box>& clip, GenerateSummary& sum)
        : store_(store), opt_(opt), sum_(sum) {
        build_.clip = clip;
    }

    void way(const osmium::Way& way) {
        ++sum_.ways_read;
        const char* highway = way.tags()["highway"];
        if (!highway || !is_drivable(highway, opt_.include_service)) return;
        // Areas drawn as highways are squares, not roads.
        const char* area = way.tags()["area"];
        if (area && std::string_view(area) == "yes") return;
        ++sum_.highways;

        nodes_.clear();
        for (const auto& n : way.nodes()) {
            if (!n.location().valid()) {
                sum_.warnings.add("way: missing nodes",
                                  "way " + std::to_string(way.id()) + " refers to node " + std::to_string(n.ref()));
                return;
            }
            nodes_.push_back({n.location().lon(), n.location().lat()});
        }
        if (build_.clip) {
            bool any_inside = false;
            for (const auto& p : nodes_) any_inside = any_inside || build_.clip->contains(p);
            if (!any_inside && !crosses(*build_.clip)) {
                ++sum_.outside_bounds;
                return;
            }
        }

        Tags tags;
        for (const auto& t : way.tags()) tags.set(t.key(), t.value());
        Road proto;
        proto.highway = highway;
        if (const char* name = way.tags()["name"]) proto.name = name;
        proto.tags_json = tags.to_json();
        proto.layout = interpret_lanes(tags, opt_.driving_side, sum_.warnings);

        auto built = build_road(way.id(), nodes_, proto, build_, sum_.warnings);
        if (built.empty()) return;
        ++sum_.roads_used;
        for (auto& b : built) {
            store_.insert_road(b.road);
            ++sum_.roads_written;
            for (auto& m : b.markings) {
                m.road_id = b.road.id;
                store_.insert_marking(m);
                ++sum_.markings_written;
            }
        }
    }

private:
    /// Whether the node bounding box overlaps the clip box (a way may cross it with no node inside).
    bool crosses(const Box& b) const {
        Box nb{nodes_[0].lon, nodes_[0].lat, nodes_[0].lon, nodes_[0].lat};
        for (const auto& p : nodes_) {
            nb.min_lon = std::min(nb.min_lon, p.lon), nb.max_lon = std::max(nb.max_lon, p.lon);
            nb.min_lat = std::min(nb.min_lat, p.lat), nb.max_lat = std::max(nb.max_lat, p.lat);
        }
        return nb.min_lon <= b.max_lon && nb.max_lon >= b.min_lon && nb.min_lat <= b.max_lat && nb.max_lat >= b.min_lat;
    }

    Store& store_;
    const GenerateOptions& opt_;
    GenerateSummary& sum_;
    BuildOptions build_;
    std::vector<LonLat> nodes_;
};

std::string iso_time(std::time_t t) {
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return buf;
}

std::string box_string(const Box& b) {
    return std::to_string(b.min_lon) + "," + std::to_string(b.min_lat) + "," + std::to_string(b.max_lon) + "," +
           std::to_string(b.max_lat);
}

} // namespace

GenerateSummary generate(const GenerateOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(opt.input, ec)) throw InputError("input '" + opt.input + "' does not exist");
    if (fs::is_directory(opt.input, ec)) throw InputError("input '" + opt.input + "' is a directory");
    if (opt.output.empty()) throw InputError("no output given (-o MAP.sqlite)");
    if (fs::exists(opt.output, ec) && !opt.overwrite) {
        throw InputError("output '" + opt.output + "' exists (use --overwrite to replace it)");
    }
    if (fs::exists(opt.output, ec) && fs::equivalent(opt.input, opt.output, ec)) {
        throw InputError("output '" + opt.output + "' is the input file");
    }

    GenerateSummary sum;
    AtomicFile out(opt.output);
    try {
        osmium::io::File file(opt.input);
        // No metadata (version, timestamp, user): lanemap never uses it, and skipping it halves decoding.
        osmium::io::Reader reader(file, osmium::osm_entity_bits::node | osmium::osm_entity_bits::way,
                                  osmium::io::read_meta::no);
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

        Store store = Store::create(out.temp_path());
        store.set_bulk_mode();
        Transaction tx(store);
        store.suspend_spatial_indexes();

        LocationIndex index;
        LocationHandler locations(index);
        locations.ignore_errors(); // missing nodes become a counted warning per way
        RoadHandler roads(store, opt, clip, sum);

        osmium::ProgressBar progress(reader.file_size(), opt.progress);
        while (osmium::memory::Buffer buffer = reader.read()) {
            progress.update(reader.offset());
            osmium::apply(buffer, locations, roads);
        }
        progress.done();
        reader.close();

        std::string stamp = header.get("osmosis_replication_timestamp");
        if (stamp.empty()) stamp = header.get("timestamp");
        if (stamp.empty()) {
            const auto mtime = fs::last_write_time(opt.input);
            const auto sys = std::chrono::file_clock::to_sys(mtime);
            stamp = iso_time(std::chrono::system_clock::to_time_t(sys));
        }
        store.set_meta("source_file", fs::path(opt.input).filename().string());
        store.set_meta("source_timestamp", stamp);
        store.set_meta("driving_side", std::string(to_string(opt.driving_side)));
        store.set_meta("generator", "lanemap generate");
        store.set_meta("generator_version", library_version());
        store.set_meta("created_at", iso_time(std::time(nullptr)));
        store.set_meta("attribution", "© OpenStreetMap contributors");
        store.set_meta("license", "ODbL-1.0 (derived from OpenStreetMap data)");
        store.set_meta("include_service", opt.include_service ? "yes" : "no");
        if (clip) store.set_meta("clip_bbox", box_string(*clip));
        store.restore_spatial_indexes();
        tx.commit();
    } catch (const lanemap::Error&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError("cannot read '" + opt.input + "': " + e.what());
    }
    out.commit();
    sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return sum;
}

} // namespace lanemap::gen
