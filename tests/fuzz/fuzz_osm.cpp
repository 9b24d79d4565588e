// libFuzzer: OSM XML through libosmium's reader (what `lanemap generate` reads) and every way's tags
// through the lane interpretation, as the generator does first. Any bytes: ways or a reader error.
#include "lanemap/generator/lanes.hpp"

#include <osmium/handler.hpp>
#include <osmium/io/xml_input.hpp>
#include <osmium/visitor.hpp>

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace {
struct Lanes : osmium::handler::Handler {
    void way(const osmium::Way& w) {
        lanemap::gen::Tags t;
        for (const auto& tag : w.tags()) t.set(tag.key(), tag.value());
        lanemap::gen::Warnings warn;
        const auto l = lanemap::gen::interpret_lanes(t, lanemap::DrivingSide::right, warn);
        if (l.markings.size() != l.lanes.size() + 1) std::abort();
    }
};
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        osmium::io::File file(reinterpret_cast<const char*>(data), size, "osm");
        osmium::io::Reader reader(file, osmium::io::read_meta::no);
        Lanes lanes;
        osmium::apply(reader, lanes);
        reader.close();
    } catch (const std::exception&) {
        // libosmium's xml_error, format errors: the generator turns them into one error line
    }
    return 0;
}
