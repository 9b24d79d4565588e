// libFuzzer: the readers of a drive log, of KITTI's calibration files and of a ROS bag's messages: an
// OXTS record, a KITTI timestamp, a calibration file and each ROS message parser, each from the same
// bytes. Values or an InputError, bounded.
#include "lanemap/localizer/drive_log.hpp"
#include "lanemap/localizer/kitti_import.hpp"
#include "lanemap/localizer/ros_messages.hpp"
#include "lanemap/map/error.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <span>
#include <string>
#include <vector>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lanemap;
    static const std::string path = "/tmp/lanemap-fuzz-log-" + std::to_string(::getpid()) + ".txt";
    {
        std::ofstream f(path, std::ios::binary);
        f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    try {
        (void)loc::read_oxts_record(path);
    } catch (const InputError&) {
    }
    try {
        (void)loc::parse_kitti_timestamp(std::string(reinterpret_cast<const char*>(data), size));
    } catch (const InputError&) {
    }
    try {
        const loc::KittiCalibFile calib(path);
        (void)calib.get("P_rect_00", 12);
    } catch (const InputError&) {
    }
    // The fuzzer's own buffer, not a copy: a read past its end is the sanitizer's to see.
    const std::span<const std::uint8_t> bytes(data, size);
    auto ros_message = [&](auto parse) {
        try {
            (void)parse(bytes, "fuzz");
        } catch (const InputError&) {
        }
    };
    ros_message(loc::ros::parse_image);
    ros_message(loc::ros::parse_compressed_image);
    ros_message(loc::ros::parse_navsat_fix);
    ros_message(loc::ros::parse_imu);
    ros_message(loc::ros::parse_twist_stamped);
    ros_message(loc::ros::parse_camera_info);
    return 0;
}
