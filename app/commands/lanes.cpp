// lanemap lanes: the interpretation of one tag set, as JSON.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/generator/lanes.hpp"
#include "lanemap/map/layout_json.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace lanemap::cli {
namespace {

class LanesCommand : public Command {
public:
    std::string name() const override { return "lanes"; }
    std::string synopsis() const override { return "--tag KEY=VALUE [--tag ...] [OPTIONS]"; }
    std::string description() const override {
        return "Print the lanes and marking lines lanemap reads from a set of OSM tags, as JSON.\n\n"
               "Lanes are listed left to right looking along the way; marking offsets are metres from the\n"
               "OSM centreline, negative to the left. Warnings about malformed values are listed too.";
    }
    std::vector<OptionSpec> options() const override {
        return {{"tag", 't', "KEY=VALUE", "one tag of the way", true}, driving_side_option(), country_option()};
    }
    void setup(const Args& args) override {
        if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional()[0] + "'");
        const auto tags = args.all("tag");
        if (tags.empty()) throw UsageError("give the way's tags with --tag KEY=VALUE");
        for (const auto& kv : tags) {
            const auto eq = kv.find('=');
            if (eq == std::string::npos || eq == 0) throw UsageError("--tag '" + kv + "' is not KEY=VALUE");
            tags_.set(kv.substr(0, eq), kv.substr(eq + 1));
        }
        paint_ = parse_country(args, side_);
    }
    int run() override {
        gen::Warnings w;
        w.keep_messages = true;
        auto layout = gen::interpret_lanes(tags_, side_, w);
        if (paint_) gen::apply_paint_rules(layout, *paint_, tags_.get("highway").value_or(""));
        auto j = nlohmann::ordered_json::parse(layout_to_json(layout));
        j["driving_side"] = to_string(side_);
        if (paint_) j["country"] = paint_->country;
        if (layout.lanes.empty()) {
            const std::string hw(tags_.get("highway").value_or(""));
            j["note"] = "highway=" + hw + " has no carriageway: no lanes, no lines";
        }
        j["warnings"] = w.messages;
        std::cout << j.dump(2) << "\n";
        return 0;
    }

private:
    gen::Tags tags_;
    DrivingSide side_ = DrivingSide::right;
    std::optional<gen::PaintRules> paint_;
};

} // namespace

std::unique_ptr<Command> make_lanes_command() { return std::make_unique<LanesCommand>(); }

} // namespace lanemap::cli
