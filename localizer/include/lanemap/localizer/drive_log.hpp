#pragma once
// Drive logs in the KITTI raw layout, so that real KITTI drives replay as they are:
//   LOGDIR/image_02/data/0000000000.png ...   camera frames
//   LOGDIR/image_02/timestamps.txt            one "YYYY-MM-DD HH:MM:SS.nnnnnnnnn" per frame
//   LOGDIR/oxts/data/0000000000.txt ...       30 OXTS fields per frame (lat lon alt roll pitch yaw vn
//                                             ve vf vl vu ax ay az af al au wx wy wz wf wl wu
//                                             pos_accuracy vel_accuracy navstat numsats posmode
//                                             velmode orimode)
//   LOGDIR/oxts/timestamps.txt
//   LOGDIR/camera.yaml                        the camera model (OpenCV YAML, camera_model.hpp)
//   LOGDIR/ground_truth.csv                   where truth exists (simulated drives)
// Angles in radians; yaw counter-clockwise from east; roll positive right side down (OXTS: left side
// up), pitch positive nose down.
#include "lanemap/localizer/camera_model.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

namespace lanemap::loc {

struct Oxts {
    std::array<double, 30> f{};
    double lat() const { return f[0]; }
    double lon() const { return f[1]; }
    double roll() const { return f[3]; }
    double pitch() const { return f[4]; }
    double yaw() const { return f[5]; }
    double vf() const { return f[8]; }   ///< forward speed, m/s
    double wu() const { return f[22]; }  ///< yaw rate about the up axis, rad/s
    double pos_accuracy() const { return f[23]; }
    /// The receiver had a position solution: not (no satellites and posmode 0), as a logger writes
    /// in a tunnel (KITTI's OXTS: posmode 0 is NONE).
    bool has_fix() const { return !(f[26] == 0 && f[27] == 0); }
};

struct LogFrame {
    int index = 0;     ///< the frame's number in the log (its file name), kept when others are skipped
    std::string image; ///< path of the frame's PNG
    double time = 0;   ///< seconds since the log's first frame
    Oxts oxts;
};

struct DriveLog {
    std::string dir;
    CameraModel camera;
    std::vector<LogFrame> frames;
    /// Frames left out, each with why (a bad OXTS record, a timestamp that runs back), and where the
    /// replay ends early (a gap in time longer than kMaxFrameGap: the rest is another drive).
    std::vector<std::string> skipped;
    std::string ended;
};

/// The longest time between two frames a log may have, seconds.
inline constexpr double kMaxFrameGap = 10.0;

/// Reads a log directory. A frame whose timestamp does not parse or runs back, or whose OXTS record
/// has a field that is not finite or out of its physical range, is left out and named in `skipped`;
/// a gap longer than kMaxFrameGap ends the log there (`ended`). InputError naming the file when the
/// layout is broken (missing folders, counts that do not match) or no frame is good.
DriveLog read_log(const std::string& dir);
/// One OXTS record (30 numbers); InputError naming the file and the field when one is not a finite
/// number or out of its physical range (latitude, angles, speeds, rates, accuracy).
Oxts read_oxts_record(const std::string& path);
/// Writes one OXTS record as KITTI does (30 numbers on a line, `precision` significant digits).
/// Returns false when the file could not be written (errno says why), for the caller to report.
bool write_oxts_record(const std::string& path, const Oxts& record, int precision);
/// The frame folder of a log: image_02 when there (simulated logs, KITTI's left colour camera), else
/// the one image_00/01/03 present (a KITTI import of that camera).
std::string log_camera_dir(const std::string& dir);

struct TruthRow {
    int frame = 0;
    double time = 0, lat = 0, lon = 0, heading = 0; ///< degrees, radians
    double s = 0;          ///< distance driven, metres
    int lane = 0;          ///< lane rank from the right
    double lane_width = 3.5;
};

std::vector<TruthRow> read_truth(const std::string& path);
void write_truth(const std::string& path, const std::vector<TruthRow>& rows);

/// The file every log that lanemap writes holds: what wrote it, from what (JSON). Its presence, and
/// nothing in the directory but a log's own entries, is what lets --overwrite replace the directory.
inline constexpr const char* kLogMarker = "lanemap-log.json";
/// Writes the marker into `dir`: {"written_by": "lanemap <what>", ...extra}.
void write_log_marker(const std::string& dir, const std::string& what, const nlohmann::ordered_json& extra);
/// True when `dir` holds nothing but a log's own entries (frames named by number, timestamps, OXTS
/// records, camera.yaml, ground_truth.csv, the marker) and lanemap wrote it (the marker, or a
/// camera.yaml in a log of the old layout). Otherwise false, with the first stranger in `why`.
bool is_lanemap_log(const std::string& dir, std::string* why);
/// The first path components inside a log that its readers read: no output may be written there.
const std::vector<std::string>& log_input_names();

/// "YYYY-MM-DD HH:MM:SS.nnnnnnnnn" for seconds after 2026-01-01 00:00:00, and back (seconds of day plus days).
std::string kitti_timestamp(double seconds);
double parse_kitti_timestamp(const std::string& text);

} // namespace lanemap::loc
