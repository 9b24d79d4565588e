// lanemap merge: one map from the maps of regions generated apart (issue 18; deploy/README.md).
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/map/atomic_file.hpp"
#include "lanemap/map/error.hpp"
#include "lanemap/map/merge.hpp"
#include "lanemap/map/store.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace lanemap::cli {
namespace {

class MergeCommand : public Command {
public:
    std::string name() const override { return "merge"; }
    std::string synopsis() const override { return "MAP.sqlite MAP.sqlite... -o ALL.sqlite [OPTIONS]"; }
    std::string description() const override {
        return "Merge maps generated region by region into one map.\n\n"
               "Each region's map is generated from an extract of its core box plus a margin (osmium extract)\n"
               "with `lanemap generate --region CORE`, which records the core. The merge keeps from each map\n"
               "the roads whose midpoint its core owns, with their markings, paint across the road and\n"
               "symbols, and the junctions whose centre it owns (a core's min edges belong to it, its max\n"
               "edges to the next region): what lies in the margins is kept once, from the map that saw it\n"
               "whole. A map without a recorded core gives what no earlier map gave (roads by OSM way and end\n"
               "nodes, junctions by their nodes). The lines' successors are rebuilt across region borders.\n"
               "deploy/README.md has the whole recipe (regions, GNU parallel, Kubernetes, Slurm).";
    }
    std::vector<OptionSpec> options() const override {
        return {output_option("ALL.sqlite", "the merged map to write (required)"), overwrite_option("ALL.sqlite"), quiet_option(), json_option("the counts per input")};
    }
    void setup(const Args& args) override {
        inputs_ = args.positional();
        if (inputs_.empty()) throw UsageError("expected the maps to merge: MAP.sqlite MAP.sqlite...");
        output_ = required_output(args, "ALL.sqlite");
        if (output_.size() > 5 && output_.compare(output_.size() - 5, 5, ".gpkg") == 0)
            throw UsageError("-o '" + output_ + "': lanemap merge writes a SpatiaLite map (.sqlite)");
        check_output(output_, args, inputs_);
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        const auto t0 = std::chrono::steady_clock::now();
        // Every input opens before anything is written: a bad one is one error, no output.
        std::vector<Store> stores;
        for (const auto& p : inputs_) stores.push_back(Store::open(p));
        std::vector<MergeInput> got;
        std::vector<std::string> disagreed;
        StoreCounts counts;
        {
            AtomicFile out(output_);
            {
                Store store = Store::create(out.temp_path());
                store.set_bulk_mode();
                Transaction tx(store);
                MapMerge merge(store);
                for (std::size_t i = 0; i < stores.size(); ++i) got.push_back(merge.add(stores[i], inputs_[i]));
                disagreed = merge.finish();
                tx.commit();
                counts = store.counts();
            }
            out.commit();
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (json_) {
            nlohmann::ordered_json j;
            j["output"] = output_;
            for (const auto& g : got) {
                nlohmann::ordered_json e{{"map", g.path},
                                         {"core", g.core ? nlohmann::ordered_json{g.core->min_lon, g.core->min_lat, g.core->max_lon, g.core->max_lat} : nlohmann::ordered_json(nullptr)},
                                         {"roads", g.roads},
                                         {"markings", g.markings},
                                         {"junctions", g.junctions},
                                         {"transverse_markings", g.transverse},
                                         {"surface_symbols", g.symbols},
                                         {"edits", g.edits},
                                         {"roads_elsewhere", g.roads_elsewhere},
                                         {"junctions_elsewhere", g.junctions_elsewhere}};
                j["inputs"].push_back(e);
            }
            j["roads"] = counts.roads;
            j["markings"] = counts.markings;
            j["junctions"] = counts.junctions;
            j["transverse_markings"] = counts.transverse;
            j["surface_symbols"] = counts.symbols;
            j["meta_disagreed"] = disagreed;
            j["seconds"] = seconds;
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            for (const auto& g : got)
                std::fprintf(stderr, "%s: %lld roads, %lld markings, %lld junctions kept (%lld roads, %lld junctions %s)\n", g.path.c_str(),
                             static_cast<long long>(g.roads), static_cast<long long>(g.markings), static_cast<long long>(g.junctions),
                             static_cast<long long>(g.roads_elsewhere), static_cast<long long>(g.junctions_elsewhere),
                             g.core ? "outside its core" : "already kept");
            for (const auto& k : disagreed) std::fprintf(stderr, "lanemap: warning: the maps differ in meta '%s'; the first map's value is kept\n", k.c_str());
            std::fprintf(stderr, "%s: %lld roads, %lld markings, %lld junctions from %zu maps in %.1f s\n", output_.c_str(), static_cast<long long>(counts.roads),
                         static_cast<long long>(counts.markings), static_cast<long long>(counts.junctions), got.size(), seconds);
        }
        return 0;
    }

private:
    std::vector<std::string> inputs_;
    std::string output_;
    bool quiet_ = false, json_ = false;
};

} // namespace

std::unique_ptr<Command> make_merge_command() { return std::make_unique<MergeCommand>(); }

} // namespace lanemap::cli
