#include "lanemap/localizer/sim_faults.hpp"

#include "lanemap/map/error.hpp"

#include <cmath>
#include <cstdio>

namespace lanemap::loc {
namespace {

double number(const std::string& spec, const std::string& text, double lo, double hi) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
        char range[64];
        std::snprintf(range, sizeof range, "%g..%g", lo, hi);
        throw InputError("--fault '" + printable(spec) + "': '" + printable(text) + "' is not a number in " + range);
    }
    return v;
}

std::pair<std::string, std::string> two(const std::string& spec, const std::string& args, const char* what) {
    const auto colon = args.find(':');
    if (colon == std::string::npos) throw InputError("--fault '" + printable(spec) + "': expected " + what);
    return {args.substr(0, colon), args.substr(colon + 1)};
}

} // namespace

bool SimFaults::no_fix_at(double t) const {
    for (const auto& w : gnss_outages)
        if (t >= w.from && t < w.to) return true;
    return false;
}

void add_fault(SimFaults& f, const std::string& spec) {
    const auto eq = spec.find('=');
    const std::string kind = spec.substr(0, eq), args = eq == std::string::npos ? std::string() : spec.substr(eq + 1);
    if (kind == "restriped") {
        const double lanes = eq == std::string::npos ? 1.0 : number(spec, args, -1, 1);
        if (lanes != 1 && lanes != -1) throw InputError("--fault '" + printable(spec) + "': LANES must be 1 or -1");
        f.restriped_lanes = static_cast<int>(lanes);
    } else if (eq == std::string::npos) {
        throw InputError("--fault '" + printable(spec) + "' is not KIND=ARGS (gnss_outage, gnss_jump, gnss_bias, paint, occlusion, map_shift, "
                         "map_missing, restriped, frames_dropped, frame_jitter, imu_bias)");
    } else if (kind == "gnss_outage") {
        const auto [a, b] = two(spec, args, "FROM:TO in seconds");
        const SimFaults::Window w{number(spec, a, 0, 1e6), number(spec, b, 0, 1e6)};
        if (!(w.to > w.from)) throw InputError("--fault '" + printable(spec) + "': TO must be after FROM");
        f.gnss_outages.push_back(w);
    } else if (kind == "gnss_jump") {
        const auto [a, b] = two(spec, args, "AT:METRES");
        f.gnss_jumps.push_back({number(spec, a, 0, 1e6), number(spec, b, -1000, 1000)});
    } else if (kind == "gnss_bias") {
        f.gnss_bias_m = number(spec, args, 0, 100);
    } else if (kind == "paint") {
        f.paint_share = number(spec, args, 0, 1);
    } else if (kind == "occlusion") {
        f.occlusion_share = number(spec, args, 0, 0.8);
    } else if (kind == "map_shift") {
        f.map_shift_m = number(spec, args, -5, 5);
    } else if (kind == "map_missing") {
        f.map_missing_share = number(spec, args, 0, 0.8);
    } else if (kind == "frames_dropped") {
        f.frames_dropped = number(spec, args, 0, 0.9);
    } else if (kind == "frame_jitter") {
        f.frame_jitter_ms = number(spec, args, 0, 200);
    } else if (kind == "imu_bias") {
        f.imu_bias = number(spec, args, -0.1, 0.1);
    } else {
        throw InputError("--fault '" + printable(spec) + "': unknown kind '" + printable(kind) +
                         "' (gnss_outage, gnss_jump, gnss_bias, paint, occlusion, map_shift, map_missing, restriped, frames_dropped, frame_jitter, "
                         "imu_bias)");
    }
    f.specs.push_back(spec);
}

} // namespace lanemap::loc
