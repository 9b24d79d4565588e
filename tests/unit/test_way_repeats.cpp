// drop_repeated_segments: a way that passes its own segments again (JOSM's "way contains segment
// twice") is cut to the segments it travels the first time.
#include "lanemap/generator/way_repeats.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace {
using lanemap::LonLat;
using lanemap::gen::drop_repeated_segments;
using Ids = std::vector<std::int64_t>;

std::vector<LonLat> coords_of(const Ids& ids) {
    std::vector<LonLat> c;
    for (auto id : ids) c.push_back({9.5 + 1e-4 * static_cast<double>(id), 47.1});
    return c;
}

std::vector<Ids> pieces_of(const Ids& ids) {
    std::vector<Ids> out;
    for (const auto& p : drop_repeated_segments(ids, coords_of(ids)).pieces) {
        EXPECT_EQ(p.nodes.size(), p.coords.size());
        for (std::size_t i = 0; i < p.nodes.size(); ++i) EXPECT_EQ(p.coords[i].lon, coords_of({p.nodes[i]})[0].lon);
        out.push_back(p.nodes);
    }
    return out;
}
} // namespace

TEST(WayRepeats, AnOrdinaryWayIsKeptWhole) {
    const auto r = drop_repeated_segments({1, 2, 3, 4}, coords_of({1, 2, 3, 4}));
    EXPECT_EQ(r.dropped, 0u);
    EXPECT_EQ(pieces_of({1, 2, 3, 4}), (std::vector<Ids>{{1, 2, 3, 4}}));
}

TEST(WayRepeats, ARingIsKeptWhole) {
    EXPECT_EQ(pieces_of({1, 2, 3, 1}), (std::vector<Ids>{{1, 2, 3, 1}}));
    EXPECT_EQ(drop_repeated_segments({1, 2, 3, 1}, coords_of({1, 2, 3, 1})).dropped, 0u);
}

TEST(WayRepeats, ALollipopKeepsItsStickAndLoop) {
    // 1-2, then the loop 2-3-4-2: no segment twice.
    EXPECT_EQ(pieces_of({1, 2, 3, 4, 2}), (std::vector<Ids>{{1, 2, 3, 4, 2}}));
    // ... and back down the stick: 2-1 again.
    const Ids back{1, 2, 3, 4, 2, 1};
    const auto r = drop_repeated_segments(back, coords_of(back));
    EXPECT_EQ(r.dropped, 1u);
    EXPECT_EQ(r.first_from, 2);
    EXPECT_EQ(r.first_to, 1);
    EXPECT_EQ(pieces_of(back), (std::vector<Ids>{{1, 2, 3, 4, 2}}));
}

TEST(WayRepeats, GoingBackCutsTheWayWhereItLeavesTheRepeatedStretch) {
    // 1-2-3, back 3-2 (twice), then on to 5: two pieces.
    EXPECT_EQ(pieces_of({1, 2, 3, 2, 5}), (std::vector<Ids>{{1, 2, 3}, {2, 5}}));
}

TEST(WayRepeats, ARingTravelledTwiceIsOneRing) {
    const Ids twice{1, 2, 3, 1, 2, 3, 1};
    const auto r = drop_repeated_segments(twice, coords_of(twice));
    EXPECT_EQ(r.dropped, 3u);
    EXPECT_EQ(pieces_of(twice), (std::vector<Ids>{{1, 2, 3, 1}}));
}

TEST(WayRepeats, TheSameNodeTwiceInARowIsNoSegment) {
    EXPECT_EQ(pieces_of({1, 2, 2, 3}), (std::vector<Ids>{{1, 2, 3}}));
    EXPECT_EQ(drop_repeated_segments({1, 2, 2, 3}, coords_of({1, 2, 2, 3})).dropped, 0u);
}

TEST(WayRepeats, AThousandPassesOverTenNodesAreOnePass) {
    Ids zig;
    int k = 0, d = 1;
    for (int i = 0; i < 8000; ++i) {
        zig.push_back(k + 1);
        if (k + d < 0 || k + d > 9) d = -d;
        k += d;
    }
    const auto r = drop_repeated_segments(zig, coords_of(zig));
    EXPECT_EQ(r.dropped, 8000u - 1u - 9u);
    EXPECT_EQ(pieces_of(zig), (std::vector<Ids>{{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}}));
}

TEST(WayRepeats, TooShortOrMismatchedInputGivesNothing) {
    EXPECT_TRUE(drop_repeated_segments({1}, coords_of({1})).pieces.empty());
    EXPECT_TRUE(drop_repeated_segments({1, 2}, coords_of({1})).pieces.empty());
}
