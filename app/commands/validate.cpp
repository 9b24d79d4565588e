// lanemap validate: what a generator bug or a bad edit leaves behind.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/generator/validate.hpp"
#include "lanemap/map/store.hpp"

#include <cstdio>
#include <iostream>

namespace lanemap::cli {
namespace {

class ValidateCommand : public Command {
public:
    std::string name() const override { return "validate"; }
    std::string synopsis() const override { return "MAP.sqlite [--json]"; }
    std::string description() const override {
        return "Check a map: crossing markings outside junction areas, markings inside junction areas,\n"
               "gaps where a way is split, self-intersecting or invalid geometry.\n\n"
               "Exit code 1 when any error-level finding exists. Crossings of roads that share no node\n"
               "(an untagged bridge, or an OSM error) are warnings; roads on different layers are skipped.";
    }
    std::vector<OptionSpec> options() const override { return {json_option("every finding")}; }
    void setup(const Args& args) override {
        map_ = one_positional(args, "MAP.sqlite");
        json_ = args.has("json");
    }
    int run() override {
        const Store store = Store::open(map_);
        const auto r = gen::validate(store);
        if (json_) {
            std::cout << gen::report_json(r) << "\n";
        } else {
            std::printf("%s: %lld markings, %lld roads, %lld junctions\n", map_.c_str(), static_cast<long long>(r.markings),
                        static_cast<long long>(r.roads), static_cast<long long>(r.junctions));
            for (const auto& [k, n] : r.errors) std::printf("  error    %-18s %lld\n", k.c_str(), static_cast<long long>(n));
            for (const auto& [k, n] : r.warnings) std::printf("  warning  %-18s %lld\n", k.c_str(), static_cast<long long>(n));
            std::printf("%lld errors, %lld warnings\n", static_cast<long long>(r.error_count()),
                        static_cast<long long>(r.findings.size() - r.error_count()));
        }
        return r.error_count() > 0 ? 1 : 0;
    }

private:
    std::string map_;
    bool json_ = false;
};

} // namespace

std::unique_ptr<Command> make_validate_command() { return std::make_unique<ValidateCommand>(); }

} // namespace lanemap::cli
