#pragma once
// Symbols painted in the lanes, placed on the built network: turn arrows from turn:lanes before the
// end of an approach (before its stop line where it has one), and the symbols of a lane's type (the
// text of a bus lane, the bicycle of a cycle lane) where such a lane begins and then at intervals.
// Pure geometry, no I/O; the rules are in generator/README.md.
#include "lanemap/generator/network.hpp"
#include "lanemap/generator/transverse.hpp"
#include "lanemap/map/model.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lanemap::gen {

struct SymbolOptions {
    double setback = 1.0;       ///< metres from where the lines end at a junction area back to where paint may start
    double arrow_length = 5.0;  ///< metres along the lane (German RMS in towns: 5 m; 7.5 m out of town)
    double arrow_gap = 3.0;     ///< metres between an arrow's head and the stop line (or the lines' end) ahead
    double bus_length = 3.0;    ///< metres of a bus lane's text along the lane
    double bicycle_length = 1.8; ///< metres of a cycle lane's symbol along the lane
    double symbol_gap = 5.0;    ///< metres from where a bus or cycle lane begins to its first symbol
    double symbol_spacing = 100.0; ///< metres between repeats of a lane's symbol along a long stretch; 0: once
};

struct SymbolSummary {
    std::int64_t arrows = 0, bus = 0, bicycle = 0;
    std::int64_t no_room = 0; ///< arrows left out: the lane's stretch is shorter than the arrow and its gap
};

struct PlacedSymbol {
    std::size_t road = 0;  ///< index into BuiltNetwork::roads
    SurfaceSymbol symbol;  ///< road_id unset
};

/// Places the arrows and lane symbols of `net`'s roads; `transverse` (from place_transverse on the
/// same network) gives the stop lines arrows stand before.
std::vector<PlacedSymbol> place_symbols(const BuiltNetwork& net, const std::vector<PlacedTransverse>& transverse,
                                        const SymbolOptions& options, SymbolSummary& summary);

} // namespace lanemap::gen
