// ROS 1 messages from their wire bytes (the bag import's parsers): fields where the format puts them,
// a message that ends early named by its field, and the attitude of a quaternion.
#include "lanemap/localizer/ros_messages.hpp"
#include "lanemap/map/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

namespace {

using namespace lanemap;
using namespace lanemap::loc;

/// Little-endian bytes as a ROS 1 publisher writes them.
struct Bytes {
    std::vector<std::uint8_t> b;
    template <class T>
    Bytes& put(T v) {
        const auto at = b.size();
        b.resize(at + sizeof(T));
        std::memcpy(b.data() + at, &v, sizeof(T));
        return *this;
    }
    Bytes& str(const std::string& s) {
        put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
        b.insert(b.end(), s.begin(), s.end());
        return *this;
    }
    Bytes& header(std::uint32_t sec, std::uint32_t nsec, const std::string& frame) { return put<std::uint32_t>(7).put(sec).put(nsec).str(frame); }
};

TEST(RosMessages, NavSatFixFieldsInOrder) {
    Bytes m;
    m.header(1317042145, 967790592, "gps").put<std::int8_t>(2).put<std::uint16_t>(1).put(49.0149845).put(8.4342305).put(116.45);
    for (int i = 0; i < 9; ++i) m.put(i == 0 || i == 4 ? 0.5 : 0.0);
    m.put<std::uint8_t>(2);
    const auto f = ros::parse_navsat_fix(m.b, "fix 1");
    EXPECT_EQ(f.header.sec, 1317042145u);
    EXPECT_EQ(f.header.nsec, 967790592u);
    EXPECT_EQ(f.header.frame_id, "gps");
    EXPECT_EQ(f.status, 2);
    EXPECT_EQ(f.latitude, 49.0149845);
    EXPECT_EQ(f.longitude, 8.4342305);
    EXPECT_EQ(f.covariance[4], 0.5);
    EXPECT_EQ(f.covariance_type, 2);
    // One byte short: the error names the last field.
    m.b.pop_back();
    try {
        ros::parse_navsat_fix(m.b, "fix 1");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("fix 1: message ends inside position_covariance_type"), std::string::npos) << e.what();
    }
}

TEST(RosMessages, ImageAndItsDataSize) {
    Bytes m;
    m.header(5, 6, "cam").put<std::uint32_t>(2).put<std::uint32_t>(3).str("rgb8").put<std::uint8_t>(0).put<std::uint32_t>(9);
    m.put<std::uint32_t>(18);
    for (int i = 0; i < 18; ++i) m.put<std::uint8_t>(static_cast<std::uint8_t>(i));
    const auto im = ros::parse_image(m.b, "image 1");
    EXPECT_EQ(im.height, 2u);
    EXPECT_EQ(im.width, 3u);
    EXPECT_EQ(im.encoding, "rgb8");
    EXPECT_EQ(im.step, 9u);
    ASSERT_EQ(im.data.size(), 18u);
    EXPECT_EQ(im.data[17], 17);
    // A step that promises more rows than the data holds.
    Bytes short_data;
    short_data.header(5, 6, "cam").put<std::uint32_t>(4).put<std::uint32_t>(3).str("rgb8").put<std::uint8_t>(0).put<std::uint32_t>(9).put<std::uint32_t>(0);
    EXPECT_THROW(ros::parse_image(short_data.b, "image 2"), InputError);
    // A length that runs past the end.
    Bytes huge;
    huge.header(5, 6, "cam").put<std::uint32_t>(0xffffffffu);
    EXPECT_THROW(ros::parse_image(huge.b, "image 3"), InputError);
}

TEST(RosMessages, CameraInfoVariableAndFixedArrays) {
    Bytes m;
    m.header(1, 2, "cam").put<std::uint32_t>(375).put<std::uint32_t>(1242).str("plumb_bob");
    m.put<std::uint32_t>(5);
    for (double d : {-0.1, 0.01, 0.0, 0.0, 0.001}) m.put(d);
    for (double k : {721.5, 0.0, 609.6, 0.0, 721.5, 172.9, 0.0, 0.0, 1.0}) m.put(k);
    for (int i = 0; i < 9; ++i) m.put(i % 4 == 0 ? 1.0 : 0.0);
    for (int i = 0; i < 12; ++i) m.put(0.0);
    const auto c = ros::parse_camera_info(m.b, "info");
    EXPECT_EQ(c.width, 1242u);
    EXPECT_EQ(c.D.size(), 5u);
    EXPECT_EQ(c.D[0], -0.1);
    EXPECT_EQ(c.K[2], 609.6);
    EXPECT_EQ(c.K[5], 172.9);
}

TEST(RosMessages, AttitudeAndUpRateOfAQuaternion) {
    // Yaw 30 deg, pitch 5, roll -3 (ZYX), as a ROS driver states a car's orientation in ENU.
    const double r = -3 * std::numbers::pi / 180, p = 5 * std::numbers::pi / 180, y = 30 * std::numbers::pi / 180;
    const double cr = std::cos(r / 2), sr = std::sin(r / 2), cp = std::cos(p / 2), sp = std::sin(p / 2), cy = std::cos(y / 2), sy = std::sin(y / 2);
    const std::array<double, 4> q{sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy};
    const auto rpy = ros::roll_pitch_yaw(q);
    EXPECT_NEAR(rpy[0], r, 1e-12);
    EXPECT_NEAR(rpy[1], p, 1e-12);
    EXPECT_NEAR(rpy[2], y, 1e-12);
    // Level: the body's z rate is the up rate; tilted, the body rates mix into it.
    EXPECT_NEAR(ros::up_rate({0, 0, 0, 1}, {0.1, 0.2, 0.3}), 0.3, 1e-15);
    const double up = ros::up_rate(q, {0.0, 0.0, 0.1});
    EXPECT_NEAR(up, 0.1 * std::cos(r) * std::cos(p), 1e-12);
}

} // namespace
