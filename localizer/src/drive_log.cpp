#include "lanemap/localizer/drive_log.hpp"

#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"

#include <algorithm>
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
    if (std::sscanf(text.c_str(), "%d-%d-%d %d:%d:%lf", &y, &mo, &d, &h, &mi, &sec) != 6) throw InputError("bad timestamp '" + text + "'");
    // Days since an epoch are enough for differences within a log (months as 31 days is fine: a log
    // does not span a month end in practice, and only differences are used).
    const double days = (y * 12.0 + mo) * 31.0 + d;
    return days * 86400.0 + h * 3600.0 + mi * 60.0 + sec;
}

namespace {

std::vector<double> read_timestamps(const fs::path& p) {
    std::ifstream f(p);
    if (!f) throw InputError("log: cannot read '" + p.string() + "'");
    std::vector<double> t;
    std::string line;
    while (std::getline(f, line))
        if (!line.empty()) t.push_back(parse_kitti_timestamp(line));
    return t;
}

std::vector<fs::path> files_in(const fs::path& dir, const std::string& ext) {
    if (!fs::is_directory(dir)) throw InputError("log: '" + dir.string() + "' is missing");
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

DriveLog read_log(const std::string& dir) {
    if (!fs::is_directory(dir)) throw InputError("log '" + dir + "' is not a directory");
    DriveLog log;
    log.dir = dir;
    const fs::path root(dir);
    log.camera = CameraModel::load((root / "camera.yaml").string());
    const auto images = files_in(root / "image_02" / "data", ".png");
    const auto oxts = files_in(root / "oxts" / "data", ".txt");
    const auto times = read_timestamps(root / "image_02" / "timestamps.txt");
    if (images.empty()) throw InputError("log '" + dir + "' has no frames in image_02/data");
    if (images.size() != oxts.size() || images.size() != times.size())
        throw InputError("log '" + dir + "': " + std::to_string(images.size()) + " images, " + std::to_string(oxts.size()) + " oxts records and " +
                         std::to_string(times.size()) + " timestamps do not match");
    for (std::size_t i = 0; i < images.size(); ++i) {
        LogFrame fr;
        fr.image = images[i].string();
        fr.time = times[i] - times[0];
        std::ifstream f(oxts[i]);
        for (int k = 0; k < 30; ++k)
            if (!(f >> fr.oxts.f[static_cast<std::size_t>(k)])) throw InputError("log: '" + oxts[i].string() + "' has fewer than 30 numbers");
        log.frames.push_back(std::move(fr));
    }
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
        if (!f) throw Error("cannot write '" + out.temp_path() + "'");
    }
    out.commit();
}

} // namespace lanemap::loc
