#pragma once
// Option values several commands share.
#include "../cli.hpp"
#include "lanemap/map/model.hpp"

#include <string>

namespace lanemap::cli {

/// "left" | "right"; UsageError otherwise.
DrivingSide parse_driving_side(const std::string& v);
/// "minlon,minlat,maxlon,maxlat" in degrees; UsageError on anything else or an empty box.
Box parse_bbox(const std::string& v);
/// The single positional argument `what`; UsageError when missing or when there are more.
std::string one_positional(const Args& args, const std::string& what);

/// InputError when `path` exists and --overwrite was not given.
void refuse_existing(const std::string& path, const Args& args);

OptionSpec driving_side_option();
OptionSpec quiet_option();
OptionSpec json_option(const std::string& what);

} // namespace lanemap::cli
