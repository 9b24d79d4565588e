// bench_osm_repeat: an extract N times over, for bench/scale. Each copy is the input's nodes and ways
// (every tag, every node reference) with ids offset by the copy's number times (the largest id + 1)
// and coordinates shifted to their own cell of a grid (spaced by the data's extent), so the copies never
// touch: N times the real data, real roads and real junctions, in one sorted file. Relations are
// left out (lanemap reads nodes and ways).
//   bench_osm_repeat INPUT N OUTPUT
#include <osmium/builder/osm_object_builder.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/io/any_output.hpp>
#include <osmium/memory/buffer.hpp>
#include <osmium/osm/box.hpp>
#include <osmium/visitor.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

struct Copy {
    osmium::object_id_type id_offset;
    double dlon, dlat;
};

void add_node(osmium::memory::Buffer& out, const osmium::Node& n, const Copy& c) {
    {
        osmium::builder::NodeBuilder b(out);
        b.set_id(n.id() + c.id_offset);
        b.set_version(n.version() ? n.version() : 1);
        b.set_timestamp(n.timestamp());
        b.set_location(osmium::Location(n.location().lon() + c.dlon, n.location().lat() + c.dlat));
        b.set_user("");
        osmium::builder::TagListBuilder t(b);
        for (const auto& tag : n.tags()) t.add_tag(tag.key(), tag.value());
    }
    out.commit();
}

void add_way(osmium::memory::Buffer& out, const osmium::Way& w, const Copy& c) {
    {
        osmium::builder::WayBuilder b(out);
        b.set_id(w.id() + c.id_offset);
        b.set_version(w.version() ? w.version() : 1);
        b.set_timestamp(w.timestamp());
        b.set_user("");
        {
            osmium::builder::WayNodeListBuilder nl(b);
            for (const auto& r : w.nodes()) nl.add_node_ref(r.ref() + c.id_offset);
        }
        osmium::builder::TagListBuilder t(b);
        for (const auto& tag : w.tags()) t.add_tag(tag.key(), tag.value());
    }
    out.commit();
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: bench_osm_repeat INPUT N OUTPUT\n");
        return 2;
    }
    const int n = std::atoi(argv[2]);
    if (n < 1 || n > 4096) {
        std::fprintf(stderr, "lanemap: error: N '%s' is not in 1..4096\n", argv[2]);
        return 1;
    }
    try {
        osmium::io::Reader reader(argv[1], osmium::osm_entity_bits::node | osmium::osm_entity_bits::way);
        osmium::io::Header header = reader.header();
        osmium::memory::Buffer input(16 * 1024 * 1024, osmium::memory::Buffer::auto_grow::yes);
        while (osmium::memory::Buffer b = reader.read()) {
            input.add_buffer(b);
            input.commit();
        }
        reader.close();
        osmium::object_id_type max_id = 0;
        // The data's own box (a country's extract has whole ways reaching beyond its header's bounds):
        // the copies are spaced by it and the output's header is their union, so every copy is cut
        // alike and none reaches into another.
        osmium::Box box;
        for (const auto& o : input.select<osmium::OSMObject>()) {
            max_id = std::max(max_id, o.id());
            if (o.type() == osmium::item_type::node) box.extend(static_cast<const osmium::Node&>(o).location());
        }
        // Offsets in round powers of ten, so an id says which copy it is.
        osmium::object_id_type step = 1;
        while (step <= max_id) step *= 10;
        const double w = box.top_right().lon() - box.bottom_left().lon(), h = box.top_right().lat() - box.bottom_left().lat();
        const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
        std::vector<Copy> copies;
        osmium::Box all;
        for (int k = 0; k < n; ++k) {
            const Copy c{step * k, (k % cols) * w * 1.05, (k / cols) * h * 1.05};
            if (box.bottom_left().lat() + c.dlat + h > 85 || box.bottom_left().lon() + c.dlon + w > 180) {
                std::fprintf(stderr, "lanemap: error: %d copies do not fit beside the input on the globe\n", n);
                return 1;
            }
            copies.push_back(c);
            all.extend(osmium::Location(box.bottom_left().lon() + c.dlon, box.bottom_left().lat() + c.dlat));
            all.extend(osmium::Location(box.top_right().lon() + c.dlon, box.top_right().lat() + c.dlat));
        }
        osmium::io::Header out_header;
        out_header.add_box(all);
        for (const char* key : {"osmosis_replication_timestamp", "timestamp"})
            if (!header.get(key).empty()) out_header.set(key, header.get(key));
        out_header.set("generator", "lanemap bench_osm_repeat");
        osmium::io::Writer writer(argv[3], out_header, osmium::io::overwrite::allow);
        // Sorted as osmium sorts: all nodes by id (copy by copy), then all ways.
        for (const auto type : {osmium::item_type::node, osmium::item_type::way}) {
            for (const Copy& c : copies) {
                osmium::memory::Buffer out(4 * 1024 * 1024, osmium::memory::Buffer::auto_grow::yes);
                for (const auto& o : input.select<osmium::OSMObject>()) {
                    if (o.type() != type) continue;
                    if (type == osmium::item_type::node) add_node(out, static_cast<const osmium::Node&>(o), c);
                    else add_way(out, static_cast<const osmium::Way&>(o), c);
                    if (out.committed() > 3 * 1024 * 1024) {
                        writer(std::move(out));
                        out = osmium::memory::Buffer(4 * 1024 * 1024, osmium::memory::Buffer::auto_grow::yes);
                    }
                }
                if (out.committed()) writer(std::move(out));
            }
        }
        writer.close();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lanemap: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
