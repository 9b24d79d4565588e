#pragma once
// The lane layout as JSON, the form `lanemap lanes` prints and the `roads.layout` column holds:
// {"lanes":[{"type","direction","width"}...], "markings":[{"marking","style","offset"}...], ...}
#include "lanemap/map/model.hpp"

#include <string>

namespace lanemap {

/// Compact JSON (indent < 0) or pretty-printed with `indent` spaces.
std::string layout_to_json(const LaneLayout& layout, int indent = -1);
/// Throws InputError on malformed JSON or unknown enum names.
LaneLayout layout_from_json(const std::string& json);

} // namespace lanemap
