// Every case of osm2lanes' tests (../shared/data/lanes/osm2lanes-cases.yml) against our motor lanes:
// the expected lanes of type travel designated motor_vehicle (ours: travel) or bus (ours: bus), in
// order, with their direction; widths compared where the case gives them.
#include "lanemap/generator/lanes.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

using namespace lanemap;

namespace {

struct Motor {
    std::string type;
    std::string direction;
    double width = 0; // 0: not given
};

std::string describe(const std::vector<Motor>& v) {
    std::string s;
    for (const auto& m : v) s += (s.empty() ? "" : " ") + m.type + ":" + m.direction;
    return s.empty() ? "(none)" : s;
}

// Cases we do not follow, each with the reason (listed in generator/README.md too).
const std::set<std::string> kNotFollowed = {};

} // namespace

TEST(Osm2Lanes, MotorLanesMatch) {
    const std::string path = std::string(LANEMAP_DATA_DIR) + "/lanes/osm2lanes-cases.yml";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data missing: " << path;
    const YAML::Node cases = YAML::LoadFile(path);
    int total = 0, right = 0, widths = 0, widths_right = 0;
    std::vector<std::string> wrong;
    for (const auto& c : cases) {
        gen::Tags tags;
        for (const auto& kv : c["tags"]) tags.set(kv.first.as<std::string>(), kv.second.as<std::string>());
        const auto side = c["driving_side"].as<std::string>() == "left" ? DrivingSide::left : DrivingSide::right;
        std::vector<Motor> expected;
        for (const auto& l : c["road"]["lanes"]) {
            const auto type = l["type"].as<std::string>();
            const auto designated = l["designated"] ? l["designated"].as<std::string>() : "";
            if (type != "travel" || (designated != "motor_vehicle" && designated != "bus")) continue;
            Motor m{designated == "bus" ? "bus" : "travel", l["direction"] ? l["direction"].as<std::string>() : "both"};
            if (l["width"]) m.width = l["width"].as<double>();
            expected.push_back(m);
        }
        gen::Warnings w;
        const auto layout = gen::interpret_lanes(tags, side, w);
        std::vector<Motor> got;
        for (const auto& l : layout.lanes) {
            if (l.type != LaneType::travel && l.type != LaneType::bus) continue;
            got.push_back({std::string(to_string(l.type)), std::string(to_string(l.direction)), l.width});
        }
        const std::string desc = c["description"] ? c["description"].as<std::string>()
                                                  : "way " + c["way_id"].as<std::string>("?");
        ++total;
        bool ok = got.size() == expected.size();
        for (std::size_t i = 0; ok && i < got.size(); ++i) {
            ok = got[i].type == expected[i].type && got[i].direction == expected[i].direction;
        }
        if (ok) {
            ++right;
            for (std::size_t i = 0; i < got.size(); ++i) {
                if (expected[i].width > 0) {
                    ++widths;
                    // Our defaults are typical values per highway type; 0.25 m is within one national
                    // standard's spread (3.25 vs 3.50 m).
                    if (std::abs(got[i].width - expected[i].width) <= 0.25) ++widths_right;
                }
            }
        }
        const bool excused = kNotFollowed.count(desc) > 0;
        std::printf("%-4s %-60.60s expected %-40s got %s\n", ok ? "ok" : excused ? "skip" : "FAIL", desc.c_str(),
                    describe(expected).c_str(), describe(got).c_str());
        if (!ok && !excused) wrong.push_back(desc);
    }
    const double share = static_cast<double>(right) / total;
    std::printf("osm2lanes motor lanes: %d/%d right (%.1f %%), widths within 0.25 m: %d/%d\n", right, total,
                100.0 * share, widths_right, widths);
    EXPECT_GE(share, 0.95) << "wrong cases: " << wrong.size();
    EXPECT_EQ(widths_right, widths);
}
