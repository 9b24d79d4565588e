#include "common.hpp"

#include "lanemap/localizer/drive_log.hpp"
#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/output_guard.hpp"

#include <cerrno>
#include <cmath>

#include <charconv>
#include <filesystem>
#include <vector>

namespace lanemap::cli {

DrivingSide parse_driving_side(const std::string& v) {
    if (auto s = driving_side_from(v)) return *s;
    throw UsageError("--driving-side must be 'left' or 'right', not '" + v + "'");
}

Box parse_bbox(const std::string& v, const std::string& what) {
    std::vector<double> parts;
    std::size_t start = 0;
    while (start <= v.size()) {
        const auto comma = v.find(',', start);
        const std::string p = v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        double d = 0.0;
        auto [ptr, ec] = std::from_chars(p.data(), p.data() + p.size(), d);
        if (p.empty() || ec != std::errc{} || ptr != p.data() + p.size()) {
            throw UsageError(what + " '" + v + "': '" + p + "' is not a number");
        }
        parts.push_back(d);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (parts.size() != 4) throw UsageError(what + " '" + v + "' needs 4 numbers: minlon,minlat,maxlon,maxlat");
    Box b{parts[0], parts[1], parts[2], parts[3]};
    if (!b.valid() || b.min_lon < -180 || b.max_lon > 180 || b.min_lat < -90 || b.max_lat > 90) {
        throw UsageError(what + " '" + v + "' is empty or out of range");
    }
    return b;
}

long parse_integer(const std::string& v, const std::string& what, long min, long max) {
    try {
        std::size_t used = 0;
        const long n = std::stol(v, &used);
        if (used == v.size() && n >= min && n <= max) return n;
    } catch (const std::exception&) {
    }
    if (min == std::numeric_limits<long>::min() && max == std::numeric_limits<long>::max())
        throw UsageError(what + " '" + printable(v) + "' is not an integer");
    if (max == std::numeric_limits<long>::max()) throw UsageError(what + " '" + printable(v) + "' is not an integer >= " + std::to_string(min));
    throw UsageError(what + " '" + printable(v) + "' is not an integer from " + std::to_string(min) + " to " + std::to_string(max));
}

std::string required_output(const Args& args, const std::string& metavar) {
    const auto out = args.get("output");
    if (!out) throw UsageError("missing -o " + metavar);
    return *out;
}

OptionSpec output_option(const std::string& metavar, const std::string& help) { return {"output", 'o', metavar, help}; }

OptionSpec overwrite_option(const std::string& what) { return {"overwrite", 0, "", "replace " + what + " if it exists"}; }

double parse_positive(const std::string& v, const std::string& what) {
    try {
        std::size_t used = 0;
        const double d = std::stod(v, &used);
        if (used == v.size() && d > 0 && std::isfinite(d)) return d;
    } catch (const std::exception&) {
    }
    throw UsageError(what + " '" + printable(v) + "' is not a positive number");
}

std::string one_positional(const Args& args, const std::string& what) {
    const auto& p = args.positional();
    if (p.empty()) throw UsageError("missing " + what + " (see --help)");
    if (p.size() > 1) throw UsageError("unexpected argument '" + p[1] + "'");
    return p[0];
}

void check_output(const std::string& path, const Args& args, const std::vector<std::string>& inputs) {
    refuse_output_over_input(path, inputs, loc::log_input_names());
    if (std::filesystem::exists(path) && !args.has("overwrite")) {
        throw InputError("output '" + path + "' exists (use --overwrite to replace it)");
    }
}

OptionSpec driving_side_option() {
    return {"driving-side", 0, "left|right", "which side traffic keeps to (default: right)"};
}
OptionSpec country_option() {
    return {"country", 0, "CC", "ISO 3166-1 country code whose marking rules colour and size the lines (US, CA, DE, CH, LI, GB written down; others: white lines) and whose side traffic keeps to"};
}

std::optional<gen::PaintRules> parse_country(const Args& args, DrivingSide& side) {
    std::optional<gen::PaintRules> rules;
    if (const auto c = args.get("country")) {
        rules = gen::paint_rules(*c);
        if (!rules) throw UsageError("--country must be an ISO 3166-1 alpha-2 code such as DE or US, not '" + *c + "'");
        side = rules->side;
    }
    if (const auto s = args.get("driving-side")) side = parse_driving_side(*s);
    return rules;
}

OptionSpec quiet_option() { return {"quiet", 'q', "", "no progress bar and no summary"}; }
OptionSpec json_option(const std::string& what) { return {"json", 0, "", "print " + what + " as JSON"}; }

void write_text_file(const std::string& path, const std::function<void(std::FILE*)>& fill) {
    AtomicFile out(path);
    {
        std::FILE* f = std::fopen(out.temp_path().c_str(), "w");
        if (!f) out.fail_write(errno);
        fill(f);
        const bool ok = std::fflush(f) == 0 && !std::ferror(f);
        const int err = errno;
        const bool closed = std::fclose(f) == 0;
        if (!ok || !closed) out.fail_write(ok ? errno : err);
    }
    out.commit();
}

} // namespace lanemap::cli
