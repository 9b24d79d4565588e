// liblanemap_rosbag.so: ROS's bag reader behind the C table of rosbag_api.hpp.
#include "rosbag_api.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

void say(char* err, std::size_t size, const char* what) {
    if (err && size) std::snprintf(err, size, "%s", what);
}

/// What MessageInstance::write writes into: the message's serialized bytes.
struct ByteSink {
    std::vector<std::uint8_t>* bytes;
    std::uint8_t* advance(std::uint32_t n) {
        const std::size_t at = bytes->size();
        bytes->resize(at + n);
        return bytes->data() + at;
    }
};

std::vector<std::string> names(const char* const* topics, int n) { return std::vector<std::string>(topics, topics + n); }

void* open_bag(const char* path, char* err, std::size_t size) {
    try {
        auto* bag = new rosbag::Bag;
        try {
            bag->open(path, rosbag::bagmode::Read);
        } catch (...) {
            delete bag;
            throw;
        }
        return bag;
    } catch (const std::exception& e) {
        say(err, size, e.what());
    } catch (...) {
        say(err, size, "unknown error");
    }
    return nullptr;
}

void close_bag(void* bag) { delete static_cast<rosbag::Bag*>(bag); }

int topics(void* bag, lanemap_bag_topic_fn fn, void* user, char* err, std::size_t size) {
    try {
        rosbag::View all(*static_cast<rosbag::Bag*>(bag));
        for (const auto* c : all.getConnections()) fn(user, c->topic.c_str(), c->datatype.c_str());
        return 0;
    } catch (const std::exception& e) {
        say(err, size, e.what());
    }
    return -1;
}

long long count(void* bag, const char* const* t, int n, char* err, std::size_t size) {
    try {
        return rosbag::View(*static_cast<rosbag::Bag*>(bag), rosbag::TopicQuery(names(t, n))).size();
    } catch (const std::exception& e) {
        say(err, size, e.what());
    }
    return -1;
}

int read(void* bag, const char* const* t, int n, lanemap_bag_message_fn fn, void* user, char* err, std::size_t size) {
    try {
        std::vector<std::uint8_t> bytes;
        for (const rosbag::MessageInstance& m : rosbag::View(*static_cast<rosbag::Bag*>(bag), rosbag::TopicQuery(names(t, n)))) {
            bytes.clear();
            bytes.reserve(m.size());
            ByteSink sink{&bytes};
            m.write(sink);
            if (fn(user, m.getTopic().c_str(), m.getTime().sec, m.getTime().nsec, bytes.data(), bytes.size())) return 1;
        }
        return 0;
    } catch (const std::exception& e) {
        say(err, size, e.what());
    }
    return -1;
}

constexpr LanemapBagApi kApi{kLanemapBagApiVersion, open_bag, close_bag, topics, count, read};

} // namespace

extern "C" __attribute__((visibility("default"))) const LanemapBagApi* lanemap_rosbag_api(void) { return &kApi; }
