#pragma once
// ROS 1 messages from their serialized bytes (the ROS 1 wire format: little-endian, strings and
// variable arrays as a uint32 length and the items, fixed arrays as the items alone), for the bag
// import: sensor_msgs/Image, CompressedImage, NavSatFix, Imu, CameraInfo and geometry_msgs/
// TwistStamped. Pure functions over bytes, no ROS headers; each throws InputError naming `what` (the
// topic and message number) and the field that ran past the end.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace lanemap::loc::ros {

struct Header {
    std::uint32_t seq = 0;
    std::uint32_t sec = 0, nsec = 0; ///< the stamp, since 1970; 0 when the sender left it unset
    std::string frame_id;
    double stamp() const { return sec + nsec * 1e-9; }
};

struct Image {
    Header header;
    std::uint32_t height = 0, width = 0, step = 0;
    std::string encoding; ///< mono8, mono16, rgb8, bgr8, rgba8, bgra8, ...
    bool big_endian = false;
    std::vector<std::uint8_t> data;
};

struct CompressedImage {
    Header header;
    std::string format; ///< "jpeg", "png", "rgb8; jpeg compressed bgr8", ...
    std::vector<std::uint8_t> data;
};

struct NavSatFix {
    Header header;
    std::int8_t status = -1; ///< -1 no fix, 0 fix, 1 SBAS, 2 GBAS (RTK)
    std::uint16_t service = 0;
    double latitude = 0, longitude = 0, altitude = 0;
    std::array<double, 9> covariance{}; ///< ENU, m^2, row-major
    std::uint8_t covariance_type = 0;   ///< 0 unknown, 1 approximated, 2 diagonal known, 3 known
};

struct Imu {
    Header header;
    std::array<double, 4> orientation{0, 0, 0, 1}; ///< x, y, z, w: body (x forward, y left, z up) in ENU
    std::array<double, 3> angular_velocity{};       ///< rad/s, body frame
    std::array<double, 3> linear_acceleration{};    ///< m/s^2, body frame
};

struct TwistStamped {
    Header header;
    std::array<double, 3> linear{}, angular{}; ///< body frame: linear[0] is the forward speed, m/s
};

struct CameraInfo {
    Header header;
    std::uint32_t height = 0, width = 0;
    std::string distortion_model;
    std::vector<double> D;
    std::array<double, 9> K{};
    std::array<double, 9> R{};
    std::array<double, 12> P{};
};

Image parse_image(std::span<const std::uint8_t> bytes, const std::string& what);
CompressedImage parse_compressed_image(std::span<const std::uint8_t> bytes, const std::string& what);
NavSatFix parse_navsat_fix(std::span<const std::uint8_t> bytes, const std::string& what);
Imu parse_imu(std::span<const std::uint8_t> bytes, const std::string& what);
TwistStamped parse_twist_stamped(std::span<const std::uint8_t> bytes, const std::string& what);
CameraInfo parse_camera_info(std::span<const std::uint8_t> bytes, const std::string& what);

/// Roll, pitch and yaw (rad; yaw from east, counter-clockwise, as KITTI's OXTS) of a unit quaternion
/// (x, y, z, w) that turns the body frame into ENU.
std::array<double, 3> roll_pitch_yaw(const std::array<double, 4>& q);
/// The body-frame rate `w` seen about the up axis (rad/s): the third row of the rotation times w.
double up_rate(const std::array<double, 4>& q, const std::array<double, 3>& w);

} // namespace lanemap::loc::ros
