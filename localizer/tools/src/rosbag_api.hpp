#pragma once
// The ROS bag reader as a plugin: liblanemap_rosbag.so, built against ROS's own reader
// (librosbag-storage) and opened by import-rosbag when it reads a bag, so that ROS's libraries are
// not loaded by every lanemap start. A C table: no ROS or C++ library type crosses it, and no
// exception (each call reports failure with a message in `err`).
#include <cstddef>
#include <cstdint>

extern "C" {

/// Per topic: its name and message type ("sensor_msgs/Image").
typedef void (*lanemap_bag_topic_fn)(void* user, const char* topic, const char* datatype);
/// Per message, in time order: its topic, the time it was recorded, its serialized bytes. Non-zero
/// stops the reading.
typedef int (*lanemap_bag_message_fn)(void* user, const char* topic, std::uint32_t sec, std::uint32_t nsec,
                                      const std::uint8_t* data, std::size_t size);

struct LanemapBagApi {
    int version; ///< kLanemapBagApiVersion of the plugin
    /// The bag at `path` opened for reading, or null with the reason in err (at most err_size bytes).
    void* (*open)(const char* path, char* err, std::size_t err_size);
    void (*close)(void* bag);
    /// Calls fn for each topic; 0, or -1 with the reason in err.
    int (*topics)(void* bag, lanemap_bag_topic_fn fn, void* user, char* err, std::size_t err_size);
    /// How many messages the n topics hold; -1 with the reason in err.
    long long (*count)(void* bag, const char* const* topics, int n, char* err, std::size_t err_size);
    /// Calls fn for each message of the n topics in time order; 0, 1 when fn stopped it, -1 with the
    /// reason in err.
    int (*read)(void* bag, const char* const* topics, int n, lanemap_bag_message_fn fn, void* user, char* err, std::size_t err_size);
};

/// The plugin's one exported symbol.
const LanemapBagApi* lanemap_rosbag_api(void);

} // extern "C"

constexpr int kLanemapBagApiVersion = 1;
/// The plugin's file name (beside the lanemap binary in a build, in LIBDIR/lanemap installed).
constexpr const char* kLanemapBagPlugin = "liblanemap_rosbag.so";
