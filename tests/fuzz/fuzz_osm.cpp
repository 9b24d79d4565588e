// libFuzzer: what `lanemap generate` does with an extract before it writes: libosmium's reader (OSM
// XML, or PBF when the input starts as a PBF blob header does), the node locations, the road handler
// (drivable ways, lanes from their tags, passes over their own segments left out) and the whole
// network build (graph, way splits, junction areas, clusters, markings). Any bytes: a network or a
// reader error, never a crash, a hang or a sanitizer report.
#include "lanemap/generator/network.hpp"
#include "road_handler.hpp"

#include <osmium/io/any_input.hpp>
#include <osmium/visitor.hpp>

#include <cstdint>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lanemap::gen;
    // A PBF file starts with the 4-byte length of its first BlobHeader, then "OSMHeader".
    const bool pbf = size >= 13 && data[0] == 0 && data[1] == 0 && std::string(reinterpret_cast<const char*>(data) + 6, 7) == "OSMHead";
    GenerateOptions opt;
    GenerateSummary sum;
    std::vector<WayInput> ways;
    try {
        osmium::io::File file(reinterpret_cast<const char*>(data), size, pbf ? "pbf" : "osm");
        osmium::io::Reader reader(file, osmium::osm_entity_bits::node | osmium::osm_entity_bits::way, osmium::io::read_meta::no);
        LocationIndex index;
        LocationHandler locations(index);
        locations.ignore_errors();
        const std::optional<lanemap::Box> clip;
        RoadHandler roads(opt, clip, sum, ways);
        osmium::apply(reader, locations, roads);
        reader.close();
    } catch (const std::exception&) {
        return 0; // libosmium's xml_error, pbf_error, id out of range: generate's one error line
    }
    const BuiltNetwork net = build_network(ways, NetworkOptions{}, sum.warnings);
    for (const auto& r : net.roads)
        if (r.markings.size() > 1000) std::abort(); // a road of a thousand lines is a bug
    return 0;
}
