// lanemap import-lanelet2: a surveyed Lanelet2 HD map as a lanemap map (markings table).
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/generator/lanelet2.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace lanemap::cli {
namespace {

class ImportLanelet2Command : public Command {
public:
    std::string name() const override { return "import-lanelet2"; }
    std::string synopsis() const override { return "MAP.osm -o HD.sqlite [--overwrite] [--json]"; }
    std::string description() const override {
        return "Turn a Lanelet2 map (OSM XML) into a lanemap map: its painted line strings (line_thin, line_thick\n"
               "with their solid/dashed subtypes) become markings, middle where they bound two lanelets and border\n"
               "otherwise, and its stop lines paint across the road, so a surveyed HD map can serve as the truth\n"
               "world or as the map.";
    }
    std::vector<OptionSpec> options() const override {
        return {output_option("HD.sqlite", "the map to write"), overwrite_option("it"), quiet_option(), json_option("the summary")};
    }
    void setup(const Args& args) override {
        input_ = one_positional(args, "MAP.osm");
        output_ = required_output(args, "HD.sqlite");
        overwrite_ = args.has("overwrite");
        check_output(output_, args, {input_});
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        const auto s = gen::import_lanelet2(input_, output_, overwrite_);
        if (json_) {
            std::cout << nlohmann::ordered_json{{"output", output_}, {"line_strings", s.line_strings}, {"lanelets", s.lanelets},
                                                {"markings", s.markings}, {"stop_lines", s.stop_lines}, {"skipped", s.skipped}, {"lanes", s.lanes}}
                             .dump(2)
                      << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr, "lanemap: %s: %lld markings and %lld stop lines from %lld line strings (%lld not paint), %lld lanelets (%lld drivable lanes)\n",
                         output_.c_str(), static_cast<long long>(s.markings), static_cast<long long>(s.stop_lines), static_cast<long long>(s.line_strings),
                         static_cast<long long>(s.skipped), static_cast<long long>(s.lanelets), static_cast<long long>(s.lanes));
        }
        return 0;
    }

private:
    std::string input_, output_;
    bool overwrite_ = false, quiet_ = false, json_ = false;
};

} // namespace

std::unique_ptr<Command> make_import_lanelet2_command() { return std::make_unique<ImportLanelet2Command>(); }

} // namespace lanemap::cli
