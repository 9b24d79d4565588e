#include "lanemap/localizer/ros_messages.hpp"

#include "lanemap/map/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lanemap::loc::ros {
namespace {

/// Reads the ROS 1 wire format from a byte buffer, checking every read against its end.
class Reader {
public:
    Reader(std::span<const std::uint8_t> b, const std::string& what) : b_(b), what_(what) {}
    template <class T>
    T get(const char* field) {
        need(sizeof(T), field);
        T v;
        std::memcpy(&v, b_.data() + at_, sizeof(T)); // little-endian, as ROS 1 and x86/ARM hosts are
        at_ += sizeof(T);
        return v;
    }
    std::string string(const char* field) {
        const auto n = get<std::uint32_t>(field);
        need(n, field);
        std::string s(reinterpret_cast<const char*>(b_.data() + at_), n);
        at_ += n;
        return s;
    }
    std::vector<std::uint8_t> bytes(const char* field) {
        const auto n = get<std::uint32_t>(field);
        need(n, field);
        std::vector<std::uint8_t> v(b_.begin() + static_cast<std::ptrdiff_t>(at_), b_.begin() + static_cast<std::ptrdiff_t>(at_ + n));
        at_ += n;
        return v;
    }
    template <std::size_t N>
    std::array<double, N> doubles(const char* field) {
        std::array<double, N> a{};
        for (auto& v : a) v = get<double>(field);
        return a;
    }
    std::vector<double> double_array(const char* field) {
        const auto n = get<std::uint32_t>(field);
        need(static_cast<std::size_t>(n) * 8, field);
        std::vector<double> v(n);
        for (auto& d : v) d = get<double>(field);
        return v;
    }
    Header header() {
        Header h;
        h.seq = get<std::uint32_t>("header.seq");
        h.sec = get<std::uint32_t>("header.stamp");
        h.nsec = get<std::uint32_t>("header.stamp");
        h.frame_id = string("header.frame_id");
        return h;
    }

private:
    void need(std::size_t n, const char* field) const {
        if (n > b_.size() - at_) throw InputError(what_ + ": message ends inside " + field + " (" + std::to_string(b_.size()) + " bytes)");
    }
    std::span<const std::uint8_t> b_;
    std::string what_;
    std::size_t at_ = 0;
};

} // namespace

Image parse_image(std::span<const std::uint8_t> bytes, const std::string& what) {
    Reader r(bytes, what);
    Image m;
    m.header = r.header();
    m.height = r.get<std::uint32_t>("height"), m.width = r.get<std::uint32_t>("width");
    m.encoding = r.string("encoding");
    m.big_endian = r.get<std::uint8_t>("is_bigendian") != 0;
    m.step = r.get<std::uint32_t>("step");
    m.data = r.bytes("data");
    if (static_cast<std::uint64_t>(m.step) * m.height > m.data.size())
        throw InputError(what + ": " + std::to_string(m.data.size()) + " bytes of data for " + std::to_string(m.height) + " rows of " + std::to_string(m.step));
    return m;
}

CompressedImage parse_compressed_image(std::span<const std::uint8_t> bytes, const std::string& what) {
    Reader r(bytes, what);
    CompressedImage m;
    m.header = r.header();
    m.format = r.string("format");
    m.data = r.bytes("data");
    return m;
}

NavSatFix parse_navsat_fix(std::span<const std::uint8_t> bytes, const std::string& what) {
    Reader r(bytes, what);
    NavSatFix m;
    m.header = r.header();
    m.status = r.get<std::int8_t>("status.status");
    m.service = r.get<std::uint16_t>("status.service");
    m.latitude = r.get<double>("latitude"), m.longitude = r.get<double>("longitude"), m.altitude = r.get<double>("altitude");
    m.covariance = r.doubles<9>("position_covariance");
    m.covariance_type = r.get<std::uint8_t>("position_covariance_type");
    return m;
}

Imu parse_imu(std::span<const std::uint8_t> bytes, const std::string& what) {
    Reader r(bytes, what);
    Imu m;
    m.header = r.header();
    m.orientation = r.doubles<4>("orientation");
    r.doubles<9>("orientation_covariance");
    m.angular_velocity = r.doubles<3>("angular_velocity");
    r.doubles<9>("angular_velocity_covariance");
    m.linear_acceleration = r.doubles<3>("linear_acceleration");
    r.doubles<9>("linear_acceleration_covariance");
    return m;
}

TwistStamped parse_twist_stamped(std::span<const std::uint8_t> bytes, const std::string& what) {
    Reader r(bytes, what);
    TwistStamped m;
    m.header = r.header();
    m.linear = r.doubles<3>("twist.linear");
    m.angular = r.doubles<3>("twist.angular");
    return m;
}

CameraInfo parse_camera_info(std::span<const std::uint8_t> bytes, const std::string& what) {
    Reader r(bytes, what);
    CameraInfo m;
    m.header = r.header();
    m.height = r.get<std::uint32_t>("height"), m.width = r.get<std::uint32_t>("width");
    m.distortion_model = r.string("distortion_model");
    m.D = r.double_array("D");
    m.K = r.doubles<9>("K");
    m.R = r.doubles<9>("R");
    m.P = r.doubles<12>("P");
    return m;
}

std::array<double, 3> roll_pitch_yaw(const std::array<double, 4>& q) {
    const auto [x, y, z, w] = q;
    const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
    const double sp = std::clamp(2 * (w * y - z * x), -1.0, 1.0);
    const double pitch = std::asin(sp);
    const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
    return {roll, pitch, yaw};
}

double up_rate(const std::array<double, 4>& q, const std::array<double, 3>& w) {
    const auto [x, y, z, s] = q;
    // The third row of the rotation matrix of (x, y, z, s).
    const double r20 = 2 * (x * z - s * y), r21 = 2 * (y * z + s * x), r22 = 1 - 2 * (x * x + y * y);
    return r20 * w[0] + r21 * w[1] + r22 * w[2];
}

} // namespace lanemap::loc::ros
