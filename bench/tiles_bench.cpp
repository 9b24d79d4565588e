// bench/tiles: tiles against the SpatiaLite map on the same poses, in one run.
// Prints bytes per kilometre of road, sizes, and the time to fetch every marking segment within
// 50 m of a pose from each (goals: tiles <= 50 us, SpatiaLite <= 200 us).
#include "lanemap/map/store.hpp"
#include "lanemap/map/tiles.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

using namespace lanemap;

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: bench_tiles MAP.sqlite MAP.mbtiles ROAD_KM\n");
        return 1;
    }
    const Store store = Store::open(argv[1]);
    TileReader tiles(argv[2]);
    const double road_km = std::atof(argv[3]);
    // Poses as a car would meet them: along each road, vertex after vertex.
    std::vector<LonLat> poses;
    store.for_each_road([&](const Road& r) {
        if (r.junction_id || poses.size() >= 3000) return;
        for (const auto& p : r.geometry) poses.push_back(p);
    });
    using clock = std::chrono::steady_clock;
    auto time = [&](auto&& fetch, std::size_t& found) {
        found = 0;
        const auto t0 = clock::now();
        for (const auto& p : poses) found += fetch(p).size();
        return std::chrono::duration<double, std::micro>(clock::now() - t0).count() / static_cast<double>(poses.size());
    };
    std::size_t n_sql = 0, n_tiles = 0, n_cold = 0;
    // Interleaved rounds, the median of each.
    std::vector<double> sql, tile, cold;
    for (int round = 0; round < 5; ++round) {
        sql.push_back(time([&](LonLat p) { return store.segments_near(p, 50.0); }, n_sql));
        tile.push_back(time([&](LonLat p) { return tiles.segments_near(p, 50.0); }, n_tiles));
        TileReader fresh(argv[2], 1); // a cache of one tile: nearly every query decodes
        cold.push_back(time([&](LonLat p) { return fresh.segments_near(p, 50.0); }, n_cold));
    }
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    const double file_tiles = static_cast<double>(std::filesystem::file_size(argv[2]));
    const double file_sql = static_cast<double>(std::filesystem::file_size(argv[1]));
    std::printf("poses: %zu (along the roads), radius 50 m\n", poses.size());
    std::printf("SpatiaLite   %8.1f us/query  (%zu segments found)\n", median(sql), n_sql);
    std::printf("tiles        %8.1f us/query  (%zu segments found, cache of 64 tiles)\n", median(tile), n_tiles);
    std::printf("tiles, cold  %8.1f us/query  (cache of 1 tile)\n", median(cold));
    std::printf("ratio SpatiaLite/tiles: %.1f\n", median(sql) / median(tile));
    std::printf("size: tiles %.0f kB, SpatiaLite %.0f kB (%.1f%%); %.0f bytes per km of road (%.1f km)\n",
                file_tiles / 1024, file_sql / 1024, 100.0 * file_tiles / file_sql, road_km > 0 ? file_tiles / road_km : 0.0, road_km);
    return 0;
}
