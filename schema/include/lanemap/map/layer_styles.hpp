#pragma once
// Default QGIS styles for the map's layers, kept in the map's own layer_styles table (QGIS reads it
// from SpatiaLite and GeoPackage files and applies the default style when a layer is opened): the
// markings as the road shows them (border white, middle yellow; solid, dashed, double and the mixed
// styles, read left to right along the way), junction areas by review status, roads as thin grey
// centrelines; the paint across the road at its size on the ground (stop lines, zebra stripes),
// turn arrows turned along the traffic. QGIS's offsets are millimetres on the screen (metres on the
// ground for the paint across the road), positive to the right of the line.
#include <string>

namespace lanemap {

class Store;

/// QML (QGIS's style format) of each layer's default style.
std::string markings_qml();
std::string junctions_qml();
std::string roads_qml();
std::string transverse_qml();
std::string symbols_qml();

/// Writes the five default styles into `store`'s layer_styles (replacing lanemap's own earlier
/// defaults, never a style a user saved there).
void write_default_layer_styles(Store& store);

} // namespace lanemap
