// libFuzzer: tag interpretation. The input is "key=value" lines; interpret_lanes must return a layout
// of lanes+1 finite markings in order (none at all for a way without a carriageway), or warn, for any tags, in both driving sides.
#include "lanemap/generator/lanes.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lanemap;
    gen::Tags tags;
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(start, end - start);
        const auto eq = line.find('=');
        if (eq != std::string::npos) tags.set(line.substr(0, eq), line.substr(eq + 1));
        start = end + 1;
    }
    for (const auto side : {DrivingSide::right, DrivingSide::left}) {
        gen::Warnings w;
        const auto l = gen::interpret_lanes(tags, side, w);
        // A way without a carriageway (a footway, steps) has neither lanes nor lines.
        if (!(l.lanes.empty() && l.markings.empty()) && l.markings.size() != l.lanes.size() + 1) std::abort();
        for (std::size_t i = 0; i < l.markings.size(); ++i) {
            if (!std::isfinite(l.markings[i].offset)) std::abort();
            if (i > 0 && l.markings[i].offset < l.markings[i - 1].offset - 1e-9) std::abort();
        }
    }
    return 0;
}
