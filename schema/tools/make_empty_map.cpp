// Build-time tool: makes the empty map with Store::create (from scratch: this program does not link
// a template) and writes it, deflated, as the C++ source of lanemap::map_template
// (src/empty_map_template.hpp says why).
//   lanemap_make_empty_map OUT.cpp
#include "lanemap/map/store.hpp"

#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: lanemap_make_empty_map OUT.cpp\n");
        return 2;
    }
    const std::string out = argv[1], db = out + ".sqlite";
    try {
        std::filesystem::remove(db);
        int version = 0;
        {
            auto store = lanemap::Store::create(db);
            version = store.schema_version();
        }
        std::ifstream in(db, std::ios::binary);
        const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        in.close();
        std::filesystem::remove(db);
        uLongf packed_size = compressBound(static_cast<uLong>(bytes.size()));
        std::vector<unsigned char> packed(packed_size);
        if (bytes.empty() || compress2(packed.data(), &packed_size, bytes.data(), static_cast<uLong>(bytes.size()), 9) != Z_OK) {
            std::fprintf(stderr, "lanemap: error: cannot deflate the empty map\n");
            return 1;
        }
        const std::string tmp = out + ".tmp";
        {
            std::ofstream cpp(tmp);
            cpp << "// Generated at build time by schema/tools/make_empty_map.cpp. Do not edit.\n"
                   "#include \"empty_map_template.hpp\"\n\nnamespace {\nconst unsigned char kDeflated[] = {";
            for (uLongf i = 0; i < packed_size; ++i) cpp << (i % 24 ? "" : "\n    ") << static_cast<int>(packed[i]) << ',';
            cpp << "\n};\nconst lanemap::detail::EmptyMapTemplate kTemplate{kDeflated, sizeof kDeflated, " << bytes.size() << "u, " << version
                << "};\n[[maybe_unused]] const bool kRegistered = (lanemap::detail::register_empty_map_template(&kTemplate), true);\n} // namespace\n";
            if (!cpp.good()) throw std::runtime_error("cannot write " + tmp);
        }
        std::filesystem::rename(tmp, out);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lanemap: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
