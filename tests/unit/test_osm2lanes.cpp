// Every case of osm2lanes' tests (../shared/data/lanes/osm2lanes-cases.yml) as a test of its own, on
// the motor lanes: the expected lanes of type travel designated motor_vehicle (ours: travel) or bus
// (ours: bus), in order, with their direction; widths compared where the case gives them. A summary
// test prints the share and asserts >= 95 %.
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

struct Case {
    std::string name;
    gen::Tags tags;
    DrivingSide side = DrivingSide::right;
    std::vector<Motor> expected;
};

std::string describe(const std::vector<Motor>& v) {
    std::string s;
    for (const auto& m : v) s += (s.empty() ? "" : " ") + m.type + ":" + m.direction;
    return s.empty() ? "(none)" : s;
}

std::string path() { return std::string(LANEMAP_DATA_DIR) + "/lanes/osm2lanes-cases.yml"; }

std::vector<Case> load_cases() {
    std::vector<Case> out;
    if (!std::filesystem::exists(path())) return out;
    int k = 0;
    for (const auto& c : YAML::LoadFile(path())) {
        Case cs;
        // A test name: the index and, where the case has one, its OSM way.
        cs.name = "case" + std::to_string(k++) + (c["way_id"] ? "_way" + c["way_id"].as<std::string>() : std::string());
        for (const auto& kv : c["tags"]) cs.tags.set(kv.first.as<std::string>(), kv.second.as<std::string>());
        cs.side = c["driving_side"].as<std::string>() == "left" ? DrivingSide::left : DrivingSide::right;
        for (const auto& l : c["road"]["lanes"]) {
            const auto type = l["type"].as<std::string>();
            const auto designated = l["designated"] ? l["designated"].as<std::string>() : "";
            if (type != "travel" || (designated != "motor_vehicle" && designated != "bus")) continue;
            Motor m{designated == "bus" ? "bus" : "travel", l["direction"] ? l["direction"].as<std::string>() : "both"};
            if (l["width"]) m.width = l["width"].as<double>();
            cs.expected.push_back(m);
        }
        out.push_back(std::move(cs));
    }
    return out;
}

const std::vector<Case>& cases() {
    static const std::vector<Case> all = load_cases();
    return all;
}

std::vector<Motor> ours(const Case& c) {
    gen::Warnings w;
    const auto layout = gen::interpret_lanes(c.tags, c.side, w);
    std::vector<Motor> got;
    for (const auto& l : layout.lanes) {
        if (l.type != LaneType::travel && l.type != LaneType::bus) continue;
        got.push_back({std::string(to_string(l.type)), std::string(to_string(l.direction)), l.width});
    }
    return got;
}

bool same(const std::vector<Motor>& a, const std::vector<Motor>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i].type != b[i].type || a[i].direction != b[i].direction) return false;
    }
    return true;
}

// Cases we do not follow, with the reason (none at present; see generator/README.md).
const std::set<std::string> kNotFollowed = {};

class Osm2LanesCase : public testing::TestWithParam<std::size_t> {};

} // namespace

TEST_P(Osm2LanesCase, MotorLanes) {
    const Case& c = cases()[GetParam()];
    if (kNotFollowed.count(c.name)) GTEST_SKIP() << "not followed on purpose";
    const auto got = ours(c);
    ASSERT_TRUE(same(got, c.expected)) << "expected " << describe(c.expected) << ", got " << describe(got);
    for (std::size_t i = 0; i < got.size(); ++i) {
        // Our defaults are typical values per highway type; 0.25 m is within one national standard's
        // spread (3.25 vs 3.50 m).
        if (c.expected[i].width > 0) EXPECT_NEAR(got[i].width, c.expected[i].width, 0.25) << "lane " << i;
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, Osm2LanesCase, testing::Range<std::size_t>(0, cases().size()),
                         [](const testing::TestParamInfo<std::size_t>& info) { return cases()[info.param].name; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Osm2LanesCase);

TEST(Osm2Lanes, Summary) {
    if (cases().empty()) GTEST_SKIP() << "shared data missing: " << path();
    int right = 0;
    for (const auto& c : cases()) right += same(ours(c), c.expected) ? 1 : 0;
    const double share = static_cast<double>(right) / static_cast<double>(cases().size());
    std::printf("osm2lanes motor lanes: %d/%zu right (%.1f %%)\n", right, cases().size(), 100.0 * share);
    EXPECT_GE(share, 0.95);
}
