// lanemap compare: how far one map's markings are from another's, in metres.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/generator/compare.hpp"
#include "lanemap/map/store.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace lanemap::cli {
namespace {

nlohmann::ordered_json to_json(const gen::CompareStats& s) {
    return {{"samples", s.samples}, {"outside_roads", s.outside}, {"median_m", s.median}, {"p90_m", s.p90}, {"within_0_5_m", s.within_half_metre}};
}

class CompareCommand : public Command {
public:
    std::string name() const override { return "compare"; }
    std::string synopsis() const override { return "MAP.sqlite REFERENCE.sqlite [--json]"; }
    std::string description() const override {
        return "How far MAP's markings are from REFERENCE's (e.g. an OSM-derived map against an imported survey).\n\n"
               "Each painted reference marking is sampled every metre and the distance to the nearest painted\n"
               "marking of MAP is taken, where MAP has roads (within 15 m of one); then the other way round.\n"
               "Prints the median, the 90th percentile and the share within 0.5 m.";
    }
    std::vector<OptionSpec> options() const override { return {{"coverage", 0, "M", "a sample counts when within M of a road of the other map (default 15)"}, json_option("the figures")}; }
    void setup(const Args& args) override {
        if (args.positional().size() != 2) throw UsageError("expected MAP.sqlite REFERENCE.sqlite");
        map_ = args.positional()[0], ref_ = args.positional()[1];
        if (const auto c = args.get("coverage")) {
            coverage_ = parse_positive(*c, "--coverage");
        }
        json_ = args.has("json");
    }
    int run() override {
        const Store m = Store::open(map_), r = Store::open(ref_);
        const auto res = gen::compare_maps(m, r, coverage_);
        if (json_) {
            std::cout << nlohmann::ordered_json{{"map", map_}, {"reference", ref_}, {"reference_sampled", to_json(res.map_to_reference)},
                                                {"map_sampled", to_json(res.reference_to_map)}}
                             .dump(2)
                      << "\n";
            return 0;
        }
        auto line = [](const char* what, const gen::CompareStats& s) {
            std::printf("%-34s median %.2f m, p90 %.2f m, within 0.5 m %.1f %% (%ld samples, %ld away from roads)\n", what, s.median, s.p90,
                        100 * s.within_half_metre, s.samples, s.outside);
        };
        line("reference markings to the map's:", res.map_to_reference);
        line("map markings to the reference's:", res.reference_to_map);
        return 0;
    }

private:
    std::string map_, ref_;
    double coverage_ = 15.0;
    bool json_ = false;
};

} // namespace

std::unique_ptr<Command> make_compare_command() { return std::make_unique<CompareCommand>(); }

} // namespace lanemap::cli
