#pragma once
// Option values several commands share.
#include "../cli.hpp"
#include "lanemap/generator/paint_rules.hpp"
#include "lanemap/map/model.hpp"

#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace lanemap::cli {

/// "left" | "right"; UsageError otherwise.
DrivingSide parse_driving_side(const std::string& v);
/// "minlon,minlat,maxlon,maxlat" in degrees; UsageError on anything else or an empty box.
Box parse_bbox(const std::string& v, const std::string& what = "--bbox");
/// An option's integer value in [min, max]; UsageError naming the option otherwise.
long parse_integer(const std::string& v, const std::string& what, long min = std::numeric_limits<long>::min(),
                   long max = std::numeric_limits<long>::max());
/// An option's positive finite number; UsageError naming the option otherwise.
double parse_positive(const std::string& v, const std::string& what);
/// The single positional argument `what`; UsageError when missing or when there are more.
std::string one_positional(const Args& args, const std::string& what);

/// -o's value (osmium-tool's with_osm_output, lanemap's way): UsageError "missing -o METAVAR".
std::string required_output(const Args& args, const std::string& metavar);

/// InputError when `path` is one of `inputs` (or a file a log directory among them holds), whatever
/// --overwrite says, or when it exists and --overwrite was not given.
void check_output(const std::string& path, const Args& args, const std::vector<std::string>& inputs);

/// -o METAVAR and --overwrite, with their help lines: every command that writes a file or folder.
OptionSpec output_option(const std::string& metavar, const std::string& help);
OptionSpec overwrite_option(const std::string& what);
OptionSpec driving_side_option();
OptionSpec country_option();
/// --country CC and --driving-side: the country's marking rules (none without --country) and, into
/// `side`, the side traffic keeps to (--driving-side, else the country's, else right). UsageError for a
/// country that is not two letters.
std::optional<gen::PaintRules> parse_country(const Args& args, DrivingSide& side);
OptionSpec quiet_option();
OptionSpec json_option(const std::string& what);

/// Writes a text file through an AtomicFile: fill(f) prints into the temporary, which replaces `path`
/// when it is complete; a failed write (a full disk) is one error naming `path`, and `path` is left as
/// it was.
void write_text_file(const std::string& path, const std::function<void(std::FILE*)>& fill);

} // namespace lanemap::cli
