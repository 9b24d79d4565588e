#pragma once
// Whose data a map is and under what licence: the credit every view and export of the map must show
// (OpenStreetMap's "© OpenStreetMap contributors", ODbL, for a map generated from OSM; the source's
// own for roads from another vector source). Written into the map's meta (`attribution`, `license`)
// by what made it; read by the exports, the tiles and the editor.
#include <string>

namespace lanemap {

class Store;

struct SourceCredit {
    std::string attribution; ///< the credit line to show, e.g. "© OpenStreetMap contributors"
    std::string license;     ///< the licence, e.g. "ODbL-1.0 (derived from OpenStreetMap data)"

    static SourceCredit osm() { return {"© OpenStreetMap contributors", "ODbL-1.0 (derived from OpenStreetMap data)"}; }
};

/// Into the map's meta.
void write_credit(const SourceCredit& c, Store& store);
/// From the map's meta; a map without them (made before lanemap wrote them, always from OSM) is OSM's.
SourceCredit read_credit(const Store& store);

} // namespace lanemap
