#include "lanemap/localizer/rosbag_import.hpp"

#include "lanemap/localizer/angles.hpp"
#include "lanemap/localizer/drive_log.hpp"
#include "lanemap/localizer/image_codecs.hpp"
#include "lanemap/localizer/ros_messages.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/output_guard.hpp"
#include "lanemap/map/projection.hpp"

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <span>
#include <type_traits>

#if LANEMAP_HAVE_ROSBAG
#include "lanemap/map/lazy_library.hpp"
#include "rosbag_api.hpp"

#include <exception>
#include <unistd.h>
#endif

namespace lanemap::loc {
namespace fs = std::filesystem;

#if !LANEMAP_HAVE_ROSBAG

bool rosbag_supported() { return false; }

RosbagImportResult import_rosbag(const std::string&, const std::string&, const RosbagImportOptions&, const std::function<void(int, int)>&) {
    throw InputError("this lanemap was built without ROS bag support (install librosbag-storage-dev and build again)");
}

#else

bool rosbag_supported() { return true; }

namespace {

/// ROS's bag reader, through lanemap's plugin (rosbag_api.hpp), opened when the first bag is read.
const LanemapBagApi& bag_api() {
    static const LanemapBagApi* api = [] {
        // Beside the binary (a build tree), else where the install puts it.
        std::error_code ec;
        const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
        std::vector<fs::path> where;
        if (!ec) where = {exe.parent_path() / kLanemapBagPlugin, exe.parent_path() / LANEMAP_ROSBAG_PLUGIN_RELDIR / kLanemapBagPlugin};
        for (const auto& p : where) {
            if (!fs::exists(p, ec)) continue;
            void* lib = open_library(p.c_str(), "ROS bags (import-rosbag)", LANEMAP_ROSBAG_PACKAGE);
            const auto entry = reinterpret_cast<const LanemapBagApi* (*)()>(library_symbol(lib, kLanemapBagPlugin, "lanemap_rosbag_api", "the ROS bag reader"));
            const LanemapBagApi* a = entry();
            if (!a || a->version != kLanemapBagApiVersion) throw Error(p.string() + " is another lanemap's ROS bag plugin (version " + std::to_string(a ? a->version : 0) + ")");
            return a;
        }
        throw Error(std::string("lanemap's ROS bag plugin ") + kLanemapBagPlugin + " is neither beside " + (ec ? "the binary" : exe.string()) +
                    " nor in " + (exe.parent_path() / LANEMAP_ROSBAG_PLUGIN_RELDIR).lexically_normal().string() + " (a broken install)");
    }();
    return *api;
}

/// One message as the reader hands it over.
struct BagMessage {
    std::string topic;
    std::uint32_t sec = 0, nsec = 0; ///< when it was recorded
    std::span<const std::uint8_t> bytes; ///< serialized, the reader's buffer: valid during the call only
};

/// A bag open for reading; every failure of ROS's reader an InputError naming the bag.
class BagFile {
public:
    explicit BagFile(const std::string& path) : path_(path) {
        bag_ = call([&](char* err, std::size_t n) { return bag_api().open(path.c_str(), err, n); }, [](void* b) { return b == nullptr; });
    }
    ~BagFile() { bag_api().close(bag_); }
    BagFile(const BagFile&) = delete;
    BagFile& operator=(const BagFile&) = delete;

    /// Topic -> message type.
    std::map<std::string, std::string> topics() const {
        std::map<std::string, std::string> out;
        auto add = [](void* user, const char* t, const char* d) { (*static_cast<std::map<std::string, std::string>*>(user))[t] = d; };
        call([&](char* err, std::size_t n) { return bag_api().topics(bag_, add, &out, err, n); }, [](int rc) { return rc != 0; });
        return out;
    }
    long long count(const std::vector<std::string>& topics) const {
        const auto names = c_names(topics);
        return call([&](char* err, std::size_t n) { return bag_api().count(bag_, names.data(), static_cast<int>(names.size()), err, n); },
                    [](long long n) { return n < 0; });
    }
    /// fn(const BagMessage&) for each message of the topics, in time order; what fn throws comes out here.
    template <class Fn>
    void each(const std::vector<std::string>& topics, Fn&& fn) const {
        struct Ctx {
            Fn* fn;
            BagMessage m;
            std::exception_ptr error;
        } ctx{&fn, {}, nullptr};
        auto on = [](void* user, const char* topic, std::uint32_t sec, std::uint32_t nsec, const std::uint8_t* data, std::size_t size) -> int {
            auto& c = *static_cast<Ctx*>(user);
            try {
                c.m.topic = topic, c.m.sec = sec, c.m.nsec = nsec;
                c.m.bytes = {data, size};
                (*c.fn)(static_cast<const BagMessage&>(c.m));
                return 0;
            } catch (...) {
                c.error = std::current_exception();
                return 1;
            }
        };
        const auto names = c_names(topics);
        // What fn threw comes out first (the reader then reports only that the callback stopped it).
        call([&](char* err, std::size_t n) { return bag_api().read(bag_, names.data(), static_cast<int>(names.size()), on, &ctx, err, n); },
             [&](int rc) {
                 if (ctx.error) std::rethrow_exception(ctx.error);
                 return rc < 0;
             });
    }

private:
    static std::vector<const char*> c_names(const std::vector<std::string>& topics) {
        std::vector<const char*> out;
        for (const auto& t : topics) out.push_back(t.c_str());
        return out;
    }
    /// One call of the plugin with an error buffer of its own; `failed(result)` says whether it failed,
    /// and then the buffer's message is the error, naming the bag.
    template <class F, class Failed>
    std::invoke_result_t<F&, char*, std::size_t> call(F&& f, Failed&& failed) const {
        char err[512] = "";
        auto result = f(err, sizeof err);
        if (failed(result)) throw InputError("cannot read bag '" + path_ + "': " + err);
        return result;
    }
    std::string path_;
    void* bag_ = nullptr;
};

/// A message's time: its header's stamp, or the time it was recorded when the sender left it unset.
struct Stamp {
    std::uint32_t sec = 0, nsec = 0;
    double t() const { return sec + nsec * 1e-9; }
};
Stamp stamp_of(const ros::Header& h, const BagMessage& m) {
    if (h.sec != 0 || h.nsec != 0) return {h.sec, h.nsec};
    return {m.sec, m.nsec};
}
double time_of(const ros::Header& h, const BagMessage& m) { return stamp_of(h, m).t(); }

/// Linear interpolation of a time series at t (clamped at its ends); `lerp(a, b, f)` mixes two values.
template <class T, class Lerp>
T at_time(const std::vector<std::pair<double, T>>& series, double t, Lerp lerp) {
    const auto it = std::lower_bound(series.begin(), series.end(), t, [](const auto& e, double v) { return e.first < v; });
    if (it == series.begin()) return series.front().second;
    if (it == series.end()) return series.back().second;
    const auto& [t1, v1] = *it;
    const auto& [t0, v0] = *(it - 1);
    return lerp(v0, v1, t1 > t0 ? (t - t0) / (t1 - t0) : 0.0);
}

/// Seconds to the nearest sample of a series (infinite for an empty one).
template <class T>
double gap_to(const std::vector<std::pair<double, T>>& series, double t) {
    const auto it = std::lower_bound(series.begin(), series.end(), t, [](const auto& e, double v) { return e.first < v; });
    double g = 1e300;
    if (it != series.end()) g = std::min(g, it->first - t);
    if (it != series.begin()) g = std::min(g, t - (it - 1)->first);
    return g;
}

/// Eigen's slerp between two orientations (x, y, z, w), the shorter way round.
std::array<double, 4> slerp(const std::array<double, 4>& a, const std::array<double, 4>& b, double f) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(a[3], a[0], a[1], a[2]).slerp(f, Eigen::Quaterniond(b[3], b[0], b[1], b[2])).normalized();
    return {q.x(), q.y(), q.z(), q.w()};
}

template <std::size_t N>
std::array<double, N> mix(const std::array<double, N>& a, const std::array<double, N>& b, double f) {
    std::array<double, N> r{};
    for (std::size_t k = 0; k < N; ++k) r[k] = a[k] + f * (b[k] - a[k]);
    return r;
}

/// KITTI's timestamp text, "YYYY-MM-DD HH:MM:SS.nnnnnnnnn" (UTC), to the nanosecond of the stamp.
std::string kitti_time(Stamp st) {
    const auto sec = static_cast<std::time_t>(st.sec);
    const long ns = static_cast<long>(st.nsec);
    std::tm tm{};
    gmtime_r(&sec, &tm);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02d %02d:%02d:%02d.%09ld", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                  std::min(ns, 999999999L));
    return buf;
}

/// An image message as an 8-bit picture OpenCV writes (grey or BGR).
cv::Mat picture(const ros::Image& im, const std::string& what) {
    const int h = static_cast<int>(im.height), w = static_cast<int>(im.width);
    auto* data = const_cast<std::uint8_t*>(im.data.data());
    const std::string& e = im.encoding;
    cv::Mat out;
    if (e == "mono8" || e == "8UC1") out = cv::Mat(h, w, CV_8UC1, data, im.step).clone();
    else if (e == "bgr8" || e == "8UC3") out = cv::Mat(h, w, CV_8UC3, data, im.step).clone();
    else if (e == "rgb8") cv::cvtColor(cv::Mat(h, w, CV_8UC3, data, im.step), out, cv::COLOR_RGB2BGR);
    else if (e == "bgra8") cv::cvtColor(cv::Mat(h, w, CV_8UC4, data, im.step), out, cv::COLOR_BGRA2BGR);
    else if (e == "rgba8") cv::cvtColor(cv::Mat(h, w, CV_8UC4, data, im.step), out, cv::COLOR_RGBA2BGR);
    else if (e == "mono16" || e == "16UC1") {
        cv::Mat m16 = cv::Mat(h, w, CV_16UC1, data, im.step).clone();
        if (im.big_endian)
            for (int r = 0; r < h; ++r)
                for (int c = 0; c < w; ++c) {
                    auto& v = m16.at<std::uint16_t>(r, c);
                    v = static_cast<std::uint16_t>((v >> 8) | (v << 8));
                }
        m16.convertTo(out, CV_8UC1, 1.0 / 256);
    } else if (e.rfind("bayer_", 0) == 0) {
        const cv::Mat raw(h, w, CV_8UC1, data, im.step);
        const int code = e == "bayer_rggb8" ? cv::COLOR_BayerBG2BGR : e == "bayer_bggr8" ? cv::COLOR_BayerRG2BGR : e == "bayer_gbrg8" ? cv::COLOR_BayerGR2BGR : cv::COLOR_BayerGB2BGR;
        cv::cvtColor(raw, out, code);
    } else {
        throw InputError(what + ": image encoding '" + e + "' is not one lanemap reads (mono8, mono16, rgb8, bgr8, rgba8, bgra8, bayer_*8)");
    }
    return out;
}

struct Fix {
    double lat = 0, lon = 0, alt = 0;
    double accuracy = 0; ///< metres, horizontal (0: the receiver did not say)
    int status = -1;
};

} // namespace

RosbagImportResult import_rosbag(const std::string& bag_path, const std::string& out_dir, const RosbagImportOptions& o,
                                 const std::function<void(int, int)>& progress) {
    std::error_code ec;
    if (!fs::is_regular_file(bag_path, ec)) throw InputError("bag '" + bag_path + "' does not exist");
    if (o.image_topic.empty() || o.navsat_topic.empty()) throw InputError("import-rosbag needs --image-topic and --navsat-topic");
    if (o.camera.empty()) throw InputError("import-rosbag needs --camera CAM.yaml (the camera's mounting on the car; a bag does not hold it)");
    RosbagImportResult res;
    res.camera = CameraModel::load(o.camera);
    const BagFile bag(bag_path);
    {
        // The topics asked for, each there with the type it must have.
        const std::map<std::string, std::string> types = bag.topics();
        auto need = [&](const std::string& topic, std::initializer_list<const char*> allowed, const char* option) {
            if (topic.empty()) return std::string();
            const auto it = types.find(topic);
            if (it == types.end()) {
                std::string have;
                for (const auto& [t, d] : types) have += (have.empty() ? "" : ", ") + t + " (" + d + ")";
                throw InputError("bag '" + bag_path + "' has no topic '" + topic + "' (" + option + "); it has " + (have.empty() ? "none" : have));
            }
            for (const char* a : allowed)
                if (it->second == a) return it->second;
            throw InputError("bag '" + bag_path + "': topic '" + topic + "' (" + option + ") is " + it->second + ", not " + *allowed.begin());
        };
        const std::string image_type = need(o.image_topic, {"sensor_msgs/Image", "sensor_msgs/CompressedImage"}, "--image-topic");
        need(o.navsat_topic, {"sensor_msgs/NavSatFix"}, "--navsat-topic");
        need(o.imu_topic, {"sensor_msgs/Imu"}, "--imu-topic");
        need(o.twist_topic, {"geometry_msgs/TwistStamped"}, "--twist-topic");
        need(o.camera_info_topic, {"sensor_msgs/CameraInfo"}, "--camera-info-topic");

        // The slow streams, whole, in time order.
        std::vector<std::pair<double, Fix>> fixes;
        std::vector<std::pair<double, ros::Imu>> imus;
        std::vector<std::pair<double, ros::TwistStamped>> twists;
        std::optional<ros::CameraInfo> info;
        std::vector<std::string> slow{o.navsat_topic};
        for (const auto* t : {&o.imu_topic, &o.twist_topic, &o.camera_info_topic})
            if (!t->empty()) slow.push_back(*t);
        std::map<std::string, int> count;
        bag.each(slow, [&](const BagMessage& m) {
            const std::string what = "bag '" + bag_path + "', " + m.topic + " message " + std::to_string(++count[m.topic]);
            const auto& b = m.bytes;
            if (m.topic == o.navsat_topic) {
                const auto f = ros::parse_navsat_fix(b, what);
                if (!std::isfinite(f.latitude) || !std::isfinite(f.longitude) || std::abs(f.latitude) > 90 || std::abs(f.longitude) > 180) {
                    if (f.status >= 0) throw InputError(what + ": position " + std::to_string(f.latitude) + ", " + std::to_string(f.longitude) + " is not a place on Earth");
                    return; // no fix, no position: as a gap
                }
                Fix x{f.latitude, f.longitude, std::isfinite(f.altitude) ? f.altitude : 0.0, 0.0, f.status};
                if (f.covariance_type > 0 && f.covariance[0] >= 0 && f.covariance[4] >= 0) x.accuracy = std::sqrt(f.covariance[0] + f.covariance[4]);
                fixes.push_back({time_of(f.header, m), x});
            } else if (m.topic == o.imu_topic) {
                const auto i = ros::parse_imu(b, what);
                imus.push_back({time_of(i.header, m), i});
            } else if (m.topic == o.twist_topic) {
                const auto t = ros::parse_twist_stamped(b, what);
                twists.push_back({time_of(t.header, m), t});
            } else if (!info) {
                info = ros::parse_camera_info(b, what);
            }
        });
        auto by_time = [](auto& v) { std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; }); };
        by_time(fixes), by_time(imus), by_time(twists);
        if (fixes.empty()) throw InputError("bag '" + bag_path + "': topic '" + o.navsat_topic + "' has no fix with a position");
        if (info) {
            // The intrinsics as the camera driver states them (K; D in OpenCV's plumb-bob order).
            if (info->width == 0 || info->height == 0 || !(info->K[0] > 0) || !(info->K[4] > 0))
                throw InputError("bag '" + bag_path + "': topic '" + o.camera_info_topic + "' has no usable intrinsics (K)");
            res.camera.image_width = static_cast<int>(info->width), res.camera.image_height = static_cast<int>(info->height);
            res.camera.fx = info->K[0], res.camera.fy = info->K[4], res.camera.cx = info->K[2], res.camera.cy = info->K[5];
            res.camera.distortion = {};
            for (std::size_t k = 0; k < std::min<std::size_t>(5, info->D.size()); ++k) res.camera.distortion[k] = info->D[k];
            res.intrinsics_from_camera_info = true;
        }
        const LocalProjection proj({fixes.front().second.lon, fixes.front().second.lat});
        auto fix_at = [&](double t) {
            return at_time(fixes, t, [](const Fix& a, const Fix& b, double f) {
                Fix r = f < 0.5 ? a : b;
                r.lat = a.lat + f * (b.lat - a.lat), r.lon = a.lon + f * (b.lon - a.lon), r.alt = a.alt + f * (b.alt - a.alt);
                r.accuracy = a.accuracy + f * (b.accuracy - a.accuracy);
                return r;
            });
        };
        auto where = [&](double t) {
            const Fix f = fix_at(t);
            return proj.forward({f.lon, f.lat});
        };

        refuse_output_over_input(out_dir, {bag_path, o.camera}, log_input_names());
        AtomicDir out(out_dir, o.overwrite, is_lanemap_log);
        try {
            const fs::path tmp(out.temp_path());
            fs::create_directories(tmp / "image_02" / "data");
            fs::create_directories(tmp / "oxts" / "data");
            std::ofstream img_ts(tmp / "image_02" / "timestamps.txt"), oxts_ts(tmp / "oxts" / "timestamps.txt");
            const long long total = bag.count({o.image_topic});
            int n = 0;
            double first = 0, last = 0, prev_t = -1e300;
            bag.each({o.image_topic}, [&](const BagMessage& m) {
                const std::string what = "bag '" + bag_path + "', " + o.image_topic + " message " + std::to_string(n + 1);
                const auto& b = m.bytes;
                cv::Mat pic;
                Stamp st;
                if (image_type == "sensor_msgs/Image") {
                    const auto im = ros::parse_image(b, what);
                    st = stamp_of(im.header, m);
                    if (n == 0) res.encoding = im.encoding;
                    pic = picture(im, what);
                } else {
                    const auto ci = ros::parse_compressed_image(b, what);
                    st = stamp_of(ci.header, m);
                    if (n == 0) res.encoding = ci.format;
                    pic = codecs::decode(ci.data, cv::IMREAD_UNCHANGED);
                    if (pic.empty()) throw InputError(what + ": cannot decode the compressed image (format '" + ci.format + "')");
                }
                const double t = st.t();
                if (!(t > prev_t)) throw InputError(what + ": its time " + kitti_time(st) + " does not follow the frame before");
                prev_t = t;
                if (info && (pic.cols != res.camera.image_width || pic.rows != res.camera.image_height))
                    throw InputError(what + ": a " + std::to_string(pic.cols) + "x" + std::to_string(pic.rows) + " frame, the camera info says " +
                                     std::to_string(res.camera.image_width) + "x" + std::to_string(res.camera.image_height));
                if (n == 0) first = t;
                last = t;
                char name[32];
                std::snprintf(name, sizeof name, "%010d", n);
                if (!codecs::write((tmp / "image_02" / "data" / (std::string(name) + ".png")).string(), pic)) out.fail_write(errno);

                // The OXTS record of the frame's time.
                Oxts ox;
                const Fix f = fix_at(t);
                const bool fixed = f.status >= 0 && gap_to(fixes, t) <= 1.0;
                ox.f[0] = f.lat, ox.f[1] = f.lon, ox.f[2] = f.alt;
                if (!imus.empty()) {
                    const auto q = at_time(imus, t, [](const ros::Imu& a, const ros::Imu& c, double k) {
                        ros::Imu r = a;
                        r.orientation = slerp(a.orientation, c.orientation, k);
                        r.angular_velocity = mix(a.angular_velocity, c.angular_velocity, k);
                        r.linear_acceleration = mix(a.linear_acceleration, c.linear_acceleration, k);
                        return r;
                    });
                    const auto rpy = ros::roll_pitch_yaw(q.orientation);
                    ox.f[3] = rpy[0], ox.f[4] = rpy[1], ox.f[5] = rpy[2];
                    ox.f[11] = q.linear_acceleration[0], ox.f[12] = q.linear_acceleration[1], ox.f[13] = q.linear_acceleration[2];
                    ox.f[17] = q.angular_velocity[0], ox.f[18] = q.angular_velocity[1], ox.f[19] = q.angular_velocity[2];
                    ox.f[22] = ros::up_rate(q.orientation, q.angular_velocity);
                } else {
                    // Level, heading along the fixes' track over a second, its rate from the heading's change.
                    auto heading = [&](double at) {
                        const Point2 a = where(at - 0.5), c = where(at + 0.5);
                        return std::atan2(c.y - a.y, c.x - a.x);
                    };
                    ox.f[5] = heading(t);
                    ox.f[22] = wrap_pi(heading(t + 0.25) - heading(t - 0.25)) / 0.5;
                }
                if (!twists.empty()) {
                    ox.f[8] = at_time(twists, t, [](const ros::TwistStamped& a, const ros::TwistStamped& c, double k) {
                                  ros::TwistStamped r = a;
                                  r.linear = mix(a.linear, c.linear, k);
                                  return r;
                              }).linear[0];
                } else {
                    const Point2 a = where(t - 0.5), c = where(t + 0.5);
                    ox.f[8] = std::hypot(c.x - a.x, c.y - a.y);
                }
                ox.f[23] = f.accuracy > 0 ? f.accuracy : 2.0; // unstated: a plain receiver's
                // posmode as an OXTS logs it: 0 none, 3 a fix, 4 differential (SBAS), 6 RTK (GBAS).
                ox.f[27] = !fixed ? 0 : f.status == 2 ? 6 : f.status == 1 ? 4 : 3;
                ox.f[26] = 0;
                if (!fixed) ++res.frames_without_fix;
                if (!write_oxts_record((tmp / "oxts" / "data" / (std::string(name) + ".txt")).string(), ox, 17)) out.fail_write(errno);
                img_ts << kitti_time(st) << "\n";
                oxts_ts << kitti_time(st) << "\n";
                ++n;
                if (progress) progress(n, static_cast<int>(total));
                check_interrupted();
            });
            if (n == 0) throw InputError("bag '" + bag_path + "': topic '" + o.image_topic + "' has no frames");
            img_ts.close(), oxts_ts.close();
            if (!img_ts || !oxts_ts) out.fail_write(errno);
            res.camera.save((tmp / "camera.yaml").string());
            write_log_marker(tmp.string(), "import-rosbag",
                             {{"source", "ROS bag"},
                              {"bag", fs::absolute(bag_path).string()},
                              {"image_topic", o.image_topic},
                              {"navsat_topic", o.navsat_topic},
                              {"imu_topic", o.imu_topic},
                              {"twist_topic", o.twist_topic},
                              {"camera_info_topic", o.camera_info_topic},
                              {"camera", o.camera},
                              {"frames", n},
                              {"frames_without_fix", res.frames_without_fix}});
            out.commit();
            res.frames = n;
            res.duration_s = last - first;
        } catch (const InputError&) {
            throw;
        } catch (const std::exception&) {
            out.rethrow_write_failure();
        }
    }
    return res;
}

#endif

} // namespace lanemap::loc
