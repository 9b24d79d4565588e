// libFuzzer: one vector tile as the localizer's tile reader takes it: gzip/zlib or raw, then the MVT
// protobuf. Any bytes give lines or a TileError.
#include "lanemap/map/error.hpp"
#include "lanemap/map/tiles.hpp"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lanemap;
    const std::string blob(reinterpret_cast<const char*>(data), size);
    const TileId id{16, 34000, 22000};
    try {
        (void)decode_tile(inflate_tile(blob, id), id);
    } catch (const Error&) {
    }
    return 0;
}
