#pragma once
// `lanemap compare MAP REFERENCE`: how far one map's markings are from another's. Every painted
// reference marking is sampled every metre; each sample's distance to the nearest painted marking of
// the map is taken where the map has roads (samples farther than `coverage_m` from any of its roads
// are outside what the map claims and are counted apart). Both directions.
#include <string>

namespace lanemap {
class Store;
}

namespace lanemap::gen {

struct CompareStats {
    long samples = 0;        ///< samples where the other map has roads
    long outside = 0;        ///< samples away from the other map's roads
    double median = 0, p90 = 0; ///< metres
    double within_half_metre = 0; ///< share of samples within 0.5 m
};

struct CompareResult {
    CompareStats map_to_reference;   ///< reference markings sampled, distance to the map's
    CompareStats reference_to_map;   ///< the map's markings sampled, distance to the reference's
};

CompareResult compare_maps(const Store& map, const Store& reference, double coverage_m = 15.0);

} // namespace lanemap::gen
