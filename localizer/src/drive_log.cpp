#include "lanemap/localizer/drive_log.hpp"

#include "lanemap/localizer/log_files.hpp"

#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"

#include <cerrno>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <numbers>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace lanemap::loc {
namespace fs = std::filesystem;

std::string kitti_timestamp(double seconds) {
    const long whole = static_cast<long>(std::floor(seconds));
    const long nanos = static_cast<long>(std::llround((seconds - static_cast<double>(whole)) * 1e9));
    const long day = whole / 86400, sod = whole % 86400;
    char buf[64];
    std::snprintf(buf, sizeof buf, "2026-01-%02ld %02ld:%02ld:%02ld.%09ld", 1 + day, sod / 3600, (sod / 60) % 60, sod % 60, nanos);
    return buf;
}

double parse_kitti_timestamp(const std::string& text) {
    int y, mo, d, h, mi;
    double sec;
    if (std::sscanf(text.c_str(), "%d-%d-%d %d:%d:%lf", &y, &mo, &d, &h, &mi, &sec) != 6 || y < 1900 || y > 3000 || mo < 1 || mo > 12 || d < 1 ||
        d > 31 || h < 0 || h > 23 || mi < 0 || mi > 59 || !(sec >= 0 && sec < 61))
        throw InputError("bad timestamp '" + printable(text) + "' (not YYYY-MM-DD HH:MM:SS.fraction)");
    // Days since an epoch are enough for differences within a log (months as 31 days is fine: a log
    // does not span a month end in practice, and only differences are used).
    const double days = (y * 12.0 + mo) * 31.0 + d;
    return days * 86400.0 + h * 3600.0 + mi * 60.0 + sec;
}

namespace detail {

std::vector<fs::path> stream_files(const fs::path& dir, const std::string& ext, const std::string& who, const std::string& why) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(who + ": '" + dir.string() + "' is missing" + (why.empty() ? "" : " (" + why + ")"));
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::string> nonempty_lines(const fs::path& path, const std::string& who) {
    std::ifstream f(path);
    if (!f) throw InputError(who + ": cannot read '" + path.string() + "'");
    std::vector<std::string> out;
    std::string line;
    while (std::getline(f, line))
        if (!line.empty()) out.push_back(line);
    return out;
}

} // namespace detail

bool write_oxts_record(const std::string& path, const Oxts& record, int precision) {
    std::ofstream f(path);
    f.precision(precision);
    for (std::size_t k = 0; k < record.f.size(); ++k) f << (k ? " " : "") << record.f[k];
    f << "\n";
    f.close();
    return static_cast<bool>(f);
}

Oxts read_oxts_record(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw InputError("log: cannot read '" + path + "'");
    Oxts o;
    std::string tok;
    for (int k = 0; k < 30; ++k) {
        if (!(f >> tok)) throw InputError("log: '" + path + "' has " + std::to_string(k) + " numbers, not 30");
        char* end = nullptr;
        const double d = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0' || !std::isfinite(d))
            throw InputError("log: '" + path + "' field " + std::to_string(k + 1) + " '" + tok.substr(0, 40) + "' is not a finite number");
        o.f[static_cast<std::size_t>(k)] = d;
    }
    auto bad = [&](const char* what, double v) {
        char b[64];
        std::snprintf(b, sizeof b, "%.6g", v);
        throw InputError("log: '" + path + "': " + what + " " + b + " is out of range");
    };
    constexpr double pi = std::numbers::pi;
    if (!(std::fabs(o.lat()) < 90)) bad("latitude", o.lat());
    if (!(std::fabs(o.lon()) <= 180)) bad("longitude", o.lon());
    if (!(std::fabs(o.roll()) <= pi)) bad("roll", o.roll());
    if (!(std::fabs(o.pitch()) <= pi / 2)) bad("pitch", o.pitch());
    if (!(std::fabs(o.yaw()) <= 2 * pi)) bad("yaw", o.yaw());
    for (int k = 6; k <= 10; ++k)
        if (!(std::fabs(o.f[static_cast<std::size_t>(k)]) <= 150)) bad("a velocity (m/s)", o.f[static_cast<std::size_t>(k)]);
    for (int k = 17; k <= 22; ++k)
        if (!(std::fabs(o.f[static_cast<std::size_t>(k)]) <= 20)) bad("an angular rate (rad/s)", o.f[static_cast<std::size_t>(k)]);
    if (!(o.pos_accuracy() >= 0 && o.pos_accuracy() < 1e4)) bad("the position accuracy (m)", o.pos_accuracy());
    return o;
}

std::string log_camera_dir(const std::string& dir) {
    const fs::path root(dir);
    std::error_code ec;
    if (fs::is_directory(root / "image_02" / "data", ec)) return "image_02";
    for (const char* c : {"image_00", "image_01", "image_03"})
        if (fs::is_directory(root / c / "data", ec)) return c;
    throw InputError("log '" + dir + "' has no frames (no image_0N/data folder)");
}

DriveLog read_log(const std::string& dir) {
    if (!fs::is_directory(dir)) throw InputError("log '" + dir + "' is not a directory");
    DriveLog log;
    log.dir = dir;
    const fs::path root(dir);
    log.camera = CameraModel::load((root / "camera.yaml").string());
    const std::string cam = log_camera_dir(dir);
    const auto images = detail::stream_files(root / cam / "data", ".png", "log");
    const auto oxts = detail::stream_files(root / "oxts" / "data", ".txt", "log");
    // Unparsed: each frame's timestamp is checked with the frame.
    const auto times = detail::nonempty_lines(root / cam / "timestamps.txt", "log");
    if (images.empty()) throw InputError("log '" + dir + "' has no frames in " + cam + "/data");
    if (images.size() != oxts.size() || images.size() != times.size())
        throw InputError("log '" + dir + "': " + std::to_string(images.size()) + " images, " + std::to_string(oxts.size()) + " oxts records and " +
                         std::to_string(times.size()) + " timestamps do not match");
    // A car's logger writes garbage sometimes: a frame with a bad time or record is left out and
    // named, the rest replays; time runs forward, and a gap beyond the limit ends the drive there.
    double first = 0, last = 0;
    for (std::size_t i = 0; i < images.size(); ++i) {
        const std::string name = images[i].filename().string();
        double t = 0;
        try {
            t = parse_kitti_timestamp(times[i]);
        } catch (const InputError& e) {
            log.skipped.push_back(name + ": " + e.what());
            continue;
        }
        if (!log.frames.empty() && t < last - 1e-3) {
            log.skipped.push_back(name + ": its timestamp runs " + std::to_string(last - t) + " s back");
            continue;
        }
        if (!log.frames.empty() && t - last > kMaxFrameGap) {
            log.ended = name + ": " + std::to_string(t - last) + " s after the frame before (more than " + std::to_string(static_cast<int>(kMaxFrameGap)) +
                        " s): the replay ends before it";
            break;
        }
        LogFrame fr;
        try {
            fr.oxts = read_oxts_record(oxts[i].string());
        } catch (const InputError& e) {
            log.skipped.push_back(name + ": " + e.what());
            continue;
        }
        if (log.frames.empty()) first = t;
        last = t;
        // The number in the file's name (a log with dropped frames has gaps), else its place.
        fr.index = static_cast<int>(i);
        if (const std::string stem = images[i].stem().string(); !stem.empty() && stem.size() <= 10 &&
            std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; }))
            if (const long long n = std::stoll(stem); n <= 2147483647LL) fr.index = static_cast<int>(n);
        fr.image = images[i].string();
        fr.time = t - first;
        log.frames.push_back(std::move(fr));
    }
    if (log.frames.empty())
        throw InputError("log '" + dir + "': no good frame (" + std::to_string(log.skipped.size()) + " bad; the first: " +
                         (log.skipped.empty() ? std::string("none") : log.skipped.front()) + ")");
    return log;
}

std::vector<TruthRow> read_truth(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw InputError("cannot read truth '" + path + "'");
    std::string line;
    std::getline(f, line);
    if (line.rfind("frame,time,lat,lon,heading", 0) != 0) throw InputError("'" + path + "' is not a lanemap ground_truth.csv");
    std::vector<TruthRow> rows;
    int n = 1;
    while (std::getline(f, line)) {
        ++n;
        if (line.empty()) continue;
        TruthRow r;
        if (std::sscanf(line.c_str(), "%d,%lf,%lf,%lf,%lf,%lf,%d,%lf", &r.frame, &r.time, &r.lat, &r.lon, &r.heading, &r.s, &r.lane, &r.lane_width) != 8)
            throw InputError("'" + path + "' line " + std::to_string(n) + " is malformed");
        if (!(std::fabs(r.lat) < 90 && std::fabs(r.lon) <= 180 && std::fabs(r.heading) <= 100 && std::isfinite(r.time) && std::isfinite(r.s) &&
              r.lane_width > 0 && r.lane_width < 50))
            throw InputError("'" + path + "' line " + std::to_string(n) + ": a value is not finite or out of range (" + printable(line, 120) + ")");
        rows.push_back(r);
    }
    return rows;
}

void write_truth(const std::string& path, const std::vector<TruthRow>& rows) {
    AtomicFile out(path);
    {
        std::ofstream f(out.temp_path());
        f << "frame,time,lat,lon,heading,s,lane,lane_width\n";
        char buf[256];
        for (const auto& r : rows) {
            std::snprintf(buf, sizeof buf, "%d,%.3f,%.9f,%.9f,%.6f,%.3f,%d,%.2f\n", r.frame, r.time, r.lat, r.lon, r.heading, r.s, r.lane, r.lane_width);
            f << buf;
        }
        f.close();
        if (!f) out.fail_write(errno);
    }
    out.commit();
}

void write_log_marker(const std::string& dir, const std::string& what, const nlohmann::ordered_json& extra) {
    nlohmann::ordered_json j{{"written_by", "lanemap " + what}};
    for (const auto& [k, v] : extra.items()) j[k] = v;
    AtomicFile out((fs::path(dir) / kLogMarker).string());
    {
        std::ofstream f(out.temp_path());
        // Paths and names from the user may hold any bytes: replace what is not UTF-8 instead of failing.
        f << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        f.close();
        if (!f) out.fail_write(errno);
    }
    out.commit();
}

const std::vector<std::string>& log_input_names() {
    static const std::vector<std::string> names{"camera.yaml", "ground_truth.csv", kLogMarker, "image_00", "image_01", "image_02", "image_03", "oxts",
                                                "given_map.sqlite"};
    return names;
}

namespace {

bool numbered(const std::string& name, const std::string& ext) {
    if (name.size() != 10 + ext.size() || name.compare(10, ext.size(), ext) != 0) return false;
    return std::all_of(name.begin(), name.begin() + 10, [](char c) { return c >= '0' && c <= '9'; });
}

/// A frame or OXTS folder: data/ of numbered files, timestamps.txt, (OXTS) dataformat.txt.
bool stream_dir_ok(const fs::path& d, const std::string& ext, std::string* why) {
    std::error_code ec;
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string n = it->path().filename().string();
        if (n == "timestamps.txt" || n == "dataformat.txt") continue;
        if (n == "data" && it->is_directory()) {
            for (fs::directory_iterator jt(it->path(), ec); !ec && jt != end; jt.increment(ec))
                if (!numbered(jt->path().filename().string(), ext)) {
                    *why = "'" + jt->path().string() + "' is not a frame";
                    return false;
                }
            continue;
        }
        *why = "'" + it->path().string() + "' is not part of a log";
        return false;
    }
    return !ec;
}

} // namespace

bool is_lanemap_log(const std::string& dir, std::string* why) {
    std::string dummy;
    if (!why) why = &dummy;
    std::error_code ec;
    bool marker = false, camera = false, empty = true;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        empty = false;
        const std::string n = it->path().filename().string();
        if (n == kLogMarker) marker = true;
        else if (n == "camera.yaml") camera = true;
        else if (n == "ground_truth.csv" || n == "given_map.sqlite") continue;
        else if (it->is_directory() && (n == "oxts" || (n.size() == 8 && n.compare(0, 6, "image_") == 0 && n[6] == '0' && n[7] >= '0' && n[7] <= '3'))) {
            if (!stream_dir_ok(it->path(), n == "oxts" ? ".txt" : ".png", why)) return false;
        } else {
            *why = "'" + it->path().string() + "' is not part of a log";
            return false;
        }
    }
    if (ec) {
        *why = "cannot list '" + dir + "': " + ec.message();
        return false;
    }
    if (empty || marker || camera) return true;
    *why = "no " + std::string(kLogMarker) + " or camera.yaml in it";
    return false;
}

} // namespace lanemap::loc
