#pragma once
// How the map's meta table writes boxes and times (schema/README.md), for every writer and reader of
// those keys (generate, merge).
#include "lanemap/map/model.hpp"

#include <ctime>
#include <optional>
#include <string>

namespace lanemap {

/// "minlon,minlat,maxlon,maxlat" with six decimals (about 0.1 m): clip_bbox.
std::string box_text(const Box& b);
/// The same with every digit a double has (shortest round trip): region_core, whose edges must be
/// the very numbers the neighbouring region's are.
std::string exact_box_text(const Box& b);
/// Either form read back; nullopt unless four numbers making a valid box.
std::optional<Box> parse_box_text(const std::string& v);
/// ISO 8601 UTC, seconds ("2026-12-20T17:22:42Z"): created_at, source_timestamp.
std::string iso_utc(std::time_t t);

} // namespace lanemap
