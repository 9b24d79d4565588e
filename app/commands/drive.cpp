// lanemap simulate, localize and evaluate: the localizer's closed loop.
#include "../cli.hpp"
#include "common.hpp"
#include "lanemap/localizer/drive_log.hpp"
#include "lanemap/localizer/evaluate.hpp"
#include "lanemap/localizer/localizer.hpp"
#include "lanemap/localizer/simulator.hpp"
#include "lanemap/map/atomic_file.hpp"

#include <cerrno>
#include <nlohmann/json.hpp>
#include <osmium/util/progress_bar.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace lanemap::cli {
namespace {

namespace fs = std::filesystem;

std::vector<LonLat> parse_route(const std::string& v) {
    std::vector<LonLat> out;
    std::stringstream ss(v);
    std::string part;
    while (std::getline(ss, part, ';')) {
        double lat = 0, lon = 0;
        char extra = 0;
        if (std::sscanf(part.c_str(), "%lf,%lf%c", &lat, &lon, &extra) != 2 || !(lat >= -90 && lat <= 90) || !(lon >= -180 && lon <= 180))
            throw UsageError("--route point '" + printable(part) + "' is not LAT,LON in degrees");
        out.push_back({lon, lat});
    }
    if (out.size() < 2) throw UsageError("--route needs at least two LAT,LON points separated by ';'");
    return out;
}

// A drive's map findings (localizer.hpp), as localize and evaluate print them: JSON and a line each.
nlohmann::ordered_json findings_json(const std::vector<loc::MapFinding>& findings) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& m : findings)
        a.push_back({{"kind", m.kind}, {"from_frame", m.from_frame}, {"to_frame", m.to_frame}, {"frames", m.frames}, {"length_m", m.length_m},
                     {"offset_m", m.offset_m}});
    return a;
}

std::string finding_line(const loc::MapFinding& m) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the map lies %.2f m %s of the paint over %.0f m (frames %d-%d)", std::fabs(m.offset_m), m.offset_m > 0 ? "left" : "right",
                  m.length_m, m.from_frame, m.to_frame);
    return buf;
}

class SimulateCommand : public Command {
public:
    std::string name() const override { return "simulate"; }
    std::string synopsis() const override { return "MAP.sqlite -o LOGDIR [--route LAT,LON;LAT,LON...] [--frames N] [--seed S] [--gnss MODEL] [--camera CAM.yaml] [--scene real|clean] [--map-error M] [--fault KIND=ARGS]... [--frames-from LOGDIR]"; }
    std::string description() const override {
        return "Simulate a drive with known truth on a lane map and write it as a KITTI-layout log.\n\n"
               "The car drives along lane centres (random turns, or the shortest lane path through --route),\n"
               "changing lanes on multi-lane roads; camera frames are ray-cast from the map's marking lines and what a\n"
               "real street adds (--scene real, the default: worn paint with real dash lengths, textured asphalt,\n"
               "repair patches, crack sealant, kerbs, pavements, a tram track, trees and their shadows, parked and\n"
               "moving cars, clouds, auto-exposure, motion and lens blur, sensor noise; --scene clean: flat asphalt\n"
               "and perfect paint, the first simulator's frames); pitch and roll follow the suspension. --map-error M\n"
               "puts the world's paint M metres RMS off the map's lines, as a real map lies off the paint.\n"
               "GNSS: 'real' (default: white noise plus fast and slow biases fitted from the comma2k19\n"
               "drive), 'none', SIGMA_W,SIGMA_B,TAU[,SIGMA_SLOW[,TAU_SLOW]] or a comma2k19 directory to fit.\n"
               "--fault builds a fault into the drive (repeatable; each is in LOGDIR/lanemap-log.json with where it acts):\n"
               "  gnss_outage=FROM:TO   no fixes from FROM to TO seconds (posmode 0 in the records)\n"
               "  gnss_jump=AT:METRES   fixes METRES across the road for 5 s from AT seconds (multipath)\n"
               "  gnss_bias=METRES      a slow bias of that size, turning once in 300 s\n"
               "  paint=SHARE           only that share of the paint is there, in stretches\n"
               "  occlusion=SHARE       vehicles ahead hide that share of the road within 40 m\n"
               "  map_shift=METRES      the given map's lines shifted across the road (positive left) on 40-70 % of the drive\n"
               "  map_missing=SHARE     the given map lacks its lines on 30 m stretches, that share of the drive\n"
               "  frames_dropped=SHARE  that share of frames (image and record) missing\n"
               "  frame_jitter=MS       frames taken up to MS ms off their timestamps\n"
               "  imu_bias=RAD_S        a gyro bias added to the yaw rate\n"
               "Map faults write the map to give the localizer as LOGDIR/given_map.sqlite; the world stays MAP.\n"
               "LOGDIR gets image_02/, oxts/, camera.yaml and ground_truth.csv.";
    }
    std::vector<OptionSpec> options() const override {
        return {output_option("LOGDIR", "the log directory to write"),
                {"route", 0, "LAT,LON;...", "drive through these points"},
                {"frames", 0, "N", "frames at 10 Hz (default 300)"},
                {"seed", 0, "S", "random seed (default 1)"},
                {"gnss", 0, "MODEL", "GNSS error model (default real)"},
                {"speed", 0, "M/S", "cruise speed (default 12)"},
                {"camera", 0, "CAM.yaml", "camera model and mount (default: 640x360, f 520 px, 1.4 m up)"},
                {"scene", 0, "real|clean", "how hard the frames are (default real)"},
                {"map-error", 0, "M", "the world's paint lies this far off the map's lines, metres RMS (default 0)"},
                {"fault", 0, "KIND=ARGS", "a fault in the drive (see above)", true},
                {"frames-from", 0, "LOGDIR", "take the frames of this earlier log of the same drive instead of rendering them"},
                overwrite_option("LOGDIR"),
                quiet_option(),
                json_option("the summary")};
    }
    void setup(const Args& args) override {
        map_ = one_positional(args, "MAP.sqlite");
        if (!fs::is_regular_file(map_)) throw InputError("map '" + map_ + "' does not exist");
        out_ = required_output(args, "LOGDIR");
        check_output(out_, args, {map_});
        opt_.overwrite = args.has("overwrite");
        if (const auto r = args.get("route")) opt_.route = parse_route(*r);
        if (const auto f = args.get("frames")) opt_.frames = static_cast<int>(parse_integer(*f, "--frames", 1, 1000000));
        if (const auto s = args.get("seed")) opt_.seed = static_cast<std::uint64_t>(parse_integer(*s, "--seed", 0));
        if (const auto s = args.get("speed")) {
            opt_.cruise_speed = parse_positive(*s, "--speed");
            if (!(opt_.cruise_speed > 1 && opt_.cruise_speed < 60)) throw UsageError("--speed '" + *s + "' is not 1..60 m/s");
        }
        opt_.gnss = loc::parse_gnss_model(args.get("gnss").value_or("real"));
        if (const auto c = args.get("camera")) opt_.camera = loc::CameraModel::load(*c);
        if (const auto sc = args.get("scene")) {
            if (*sc != "real" && *sc != "clean") throw UsageError("--scene '" + printable(*sc) + "' is not real or clean");
            opt_.realistic = *sc == "real";
        }
        if (const auto m = args.get("map-error")) {
            opt_.map_error_m = *m == "0" ? 0.0 : parse_positive(*m, "--map-error");
            if (opt_.map_error_m > 10) throw UsageError("--map-error '" + printable(*m) + "' is not 0..10 m");
        }
        for (const auto& f : args.all("fault")) loc::add_fault(opt_.faults, f);
        if (const auto b = args.get("frames-from")) {
            opt_.frames_from = *b;
            if (!fs::is_directory(*b)) throw InputError("--frames-from '" + *b + "' is not a directory");
            check_output(out_, args, {map_, *b});
        }
        progress_ = show_progress(args);
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        osmium::ProgressBar bar(static_cast<std::size_t>(opt_.frames), progress_);
        const auto r = loc::simulate(map_, out_, opt_, [&](int done, int) { bar.update(static_cast<std::size_t>(done)); });
        bar.done();
        if (json_) {
            nlohmann::ordered_json j{{"log", out_}, {"frames", r.frames}, {"length_m", r.length_m}, {"gnss_rms_m", r.gnss_rms}, {"gnss_model", opt_.gnss.source}};
            if (opt_.faults.any()) j["faults"] = opt_.faults.specs, j["dropped"] = r.dropped, j["hidden"] = r.hidden;
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr, "lanemap: %s: %d frames, %.0f m driven, GNSS error RMS %.2f m (%s)\n", out_.c_str(), r.frames, r.length_m, r.gnss_rms,
                         opt_.gnss.source.c_str());
        }
        return 0;
    }

private:
    std::string map_, out_;
    loc::SimOptions opt_;
    bool progress_ = false, quiet_ = false, json_ = false;
};

class LocalizeCommand : public Command {
public:
    std::string name() const override { return "localize"; }
    std::string synopsis() const override { return "MAP.sqlite|MAP.mbtiles --log LOGDIR -o TRAJ.csv [--device cpu|cuda|auto] [--report REPORT.geojson]"; }
    std::string description() const override {
        return "Replay a drive log through the detector and the ICP against a lane map.\n\n"
               "MAP is the SpatiaLite map or its tiles (`lanemap tiles`). Per frame: odometry predicts, GNSS and\n"
               "the prediction form the prior, the detector's points are registered to the map's segments. TRAJ.csv\n"
               "has per frame time, lat, lon, heading, local x/y, covariance and the ICP's diagnostics. A corrupt\n"
               "tile is reported and the localizer goes on with the prior.";
    }
    std::vector<OptionSpec> options() const override {
        return {{"log", 0, "LOGDIR", "the drive log (KITTI layout)"},
                output_option("TRAJ.csv", "the trajectory to write"),
                {"device", 0, "cpu|cuda|auto", "where the detector runs (default auto)"},
                {"no-hypotheses", 0, "", "do not try the neighbouring lanes"},
                {"no-across", 0, "", "register to the lane lines only, not to stop lines and crossings"},
                {"gnss-bias", 0, "", "carry the receiver's slow bias as a state, learnt where the lines hold the car"},
                {"report", 0, "REPORT.geojson", "where the map disagrees with the paint seen (GeoJSON, for the editor's review)"},
                overwrite_option("TRAJ.csv"),
                quiet_option(),
                json_option("the summary")};
    }
    void setup(const Args& args) override {
        map_ = one_positional(args, "MAP");
        const auto log = args.get("log");
        if (!log) throw UsageError("missing --log LOGDIR");
        log_dir_ = *log;
        out_ = required_output(args, "TRAJ.csv");
        check_output(out_, args, {map_, log_dir_});
        opt_.detector.device = loc::parse_device(args.get("device").value_or("auto"));
        loc::require_device(opt_.detector.device);
        opt_.hypotheses = !args.has("no-hypotheses");
        opt_.across_lines = !args.has("no-across");
        if (args.has("gnss-bias")) opt_.use_gnss_bias();
        if (const auto r = args.get("report")) {
            report_ = *r;
            check_output(report_, args, {map_, log_dir_});
            if (fs::weakly_canonical(report_) == fs::weakly_canonical(out_)) throw UsageError("--report and -o name the same file");
        }
        progress_ = show_progress(args);
        quiet_ = args.has("quiet");
        json_ = args.has("json");
    }
    int run() override {
        const auto source = loc::open_map_source(map_);
        // The map says how far its lines may lie from the paint; a map that does not is taken as OSM.
        opt_.map_accuracy = source->accuracy().value_or(LineAccuracy::osm());
        const auto log = loc::read_log(log_dir_);
        if (!quiet_) {
            for (std::size_t k = 0; k < log.skipped.size() && k < 5; ++k)
                std::fprintf(stderr, "lanemap: warning: frame %s (left out)\n", printable(log.skipped[k], 200).c_str());
            if (log.skipped.size() > 5) std::fprintf(stderr, "lanemap: warning: %zu more frames left out\n", log.skipped.size() - 5);
            if (!log.ended.empty()) std::fprintf(stderr, "lanemap: warning: frame %s\n", printable(log.ended, 200).c_str());
        }
        loc::Localizer localizer(*source, log.camera, opt_);
        AtomicFile out(out_);
        std::ofstream f(out.temp_path());
        f << loc::traj_header() << "\n";
        osmium::ProgressBar bar(log.frames.size(), progress_);
        const auto t0 = std::chrono::steady_clock::now();
        int map_errors = 0, bad_images = 0;
        std::vector<loc::TrajRow> rows;
        rows.reserve(log.frames.size());
        for (std::size_t i = 0; i < log.frames.size(); ++i) {
            const auto& fr = log.frames[i];
            loc::RasterImage img;
            try {
                img = loc::load_bgr(fr.image);
            } catch (const InputError& e) {
                // A frame that does not decode is left out; the drive goes on with the next.
                if (bad_images++ < 5 && !quiet_) std::fprintf(stderr, "lanemap: warning: frame %d left out: %s\n", fr.index, e.what());
                continue;
            }
            auto row = localizer.step(img, fr.oxts, fr.time);
            row.frame = fr.index;
            if (row.map_error && map_errors++ < 3 && !quiet_)
                std::fprintf(stderr, "lanemap: warning: frame %zu: %s (going on with the GNSS prior)\n", i, localizer.local_map()->last_error().c_str());
            f << loc::traj_line(row) << "\n";
            rows.push_back(row);
            bar.update(i + 1);
        }
        bar.done();
        if (bad_images == static_cast<int>(log.frames.size())) throw InputError("log '" + log_dir_ + "': no frame image could be read");
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        f.close();
        if (!f) out.fail_write(errno);
        // What the drive says of the map: stretches where its lines lie off the paint.
        const auto findings = loc::map_findings(rows);
        if (!report_.empty()) {
            const std::string text = loc::findings_geojson(findings, source->attribution());
            write_text_file(report_, [&](std::FILE* rf) { std::fputs(text.c_str(), rf); });
        }
        out.commit();
        int rejected = 0, no_fix = 0, disagree = 0;
        for (const auto& r : rows) rejected += r.gnss_rejected, no_fix += !r.gnss_fix, disagree += r.fallback == loc::Fallback::map_disagrees;
        const double fps = static_cast<double>(log.frames.size()) / std::max(s, 1e-9);
        if (json_) {
            nlohmann::ordered_json j{{"trajectory", out_}, {"frames", log.frames.size()}, {"seconds", s}, {"fps", fps},
                                     {"map", source->kind()}, {"device", localizer.detector().device_name()}, {"map_errors", map_errors},
                                     {"gnss_without_fix", no_fix}, {"gnss_rejected", rejected}, {"map_disagrees", disagree}};
            j["map_findings"] = findings_json(findings);
            std::cout << j.dump(2) << "\n";
        } else if (!quiet_) {
            std::fprintf(stderr, "lanemap: %s: %zu frames in %.2f s, %.0f frames per second (%s map, detector on %s)\n", out_.c_str(), log.frames.size(), s,
                         fps, source->kind().c_str(), localizer.detector().device_name().c_str());
            if (no_fix || rejected)
                std::fprintf(stderr, "lanemap: GNSS: %d frame(s) without a fix, %d fix(es) off the prediction not used\n", no_fix, rejected);
            for (const auto& m : findings) std::fprintf(stderr, "lanemap: %s\n", finding_line(m).c_str());
        }
        return 0;
    }

private:
    std::string map_, log_dir_, out_, report_;
    loc::LocalizeOptions opt_;
    bool progress_ = false, quiet_ = false, json_ = false;
};

nlohmann::ordered_json stats_json(const loc::ErrorStats& s) { return {{"rms", s.rms}, {"p95", s.p95}, {"max", s.max}, {"frames", s.n}}; }

class EvaluateCommand : public Command {
public:
    std::string name() const override { return "evaluate"; }
    std::string synopsis() const override { return "TRAJ.csv --truth LOGDIR/ground_truth.csv [--plot OUT.png] [--map MAP --log LOGDIR [--points OUT.csv] [--map-report OUT.csv]] [--json]"; }
    std::string description() const override {
        return "Errors of a trajectory against the truth: lateral, longitudinal and heading (RMS, 95th percentile,\n"
               "max), the share of frames in the right lane (|lateral error| under half the lane width), and the\n"
               "same for the raw GNSS fixes. Longitudinal error is also split by whether the map constrained it\n"
               "(curves, crossings) or not (straight roads). --plot draws error over distance.";
    }
    std::vector<OptionSpec> options() const override {
        return {{"truth", 0, "CSV", "ground_truth.csv of the log"},
                {"map", 0, "MAP", "the longitudinal error after lines across the road of MAP; with --log: the detector and the map seen with the true pose"},
                {"log", 0, "LOGDIR", "with --map: the log the trajectory came from"},
                {"every", 0, "N", "with --map/--log: look at every N-th frame (default 1)"},
                {"points", 0, "OUT.csv", "with --map/--log: every detection with its distance to the map (CSV)"},
                {"map-report", 0, "OUT.csv", "with --map/--log: per frame, how far the map lies off the paint (CSV)"},
                {"plot", 0, "OUT.png", "error over distance"},
                overwrite_option("OUT.png"),
                json_option("the figures")};
    }
    void setup(const Args& args) override {
        traj_ = one_positional(args, "TRAJ.csv");
        const auto t = args.get("truth");
        if (!t) throw UsageError("missing --truth LOGDIR/ground_truth.csv");
        truth_ = *t;
        plot_ = args.get("plot").value_or("");
        map_ = args.get("map").value_or("");
        log_ = args.get("log").value_or("");
        if (map_.empty() && !log_.empty()) throw UsageError("--log needs --map (the detections of the log against the map)");
        if (const auto n = args.get("every")) every_ = static_cast<int>(parse_integer(*n, "--every", 1, 1000000));
        if (!plot_.empty()) check_output(plot_, args, {traj_, truth_, args.get("map").value_or(""), args.get("log").value_or("")});
        points_ = args.get("points").value_or("");
        report_ = args.get("map-report").value_or("");
        for (const auto& [out, name] : {std::pair{points_, "--points"}, std::pair{report_, "--map-report"}}) {
            if (out.empty()) continue;
            if (map_.empty() || log_.empty()) throw UsageError(std::string(name) + " needs --map and --log (the detections of the log against the map)");
            check_output(out, args, {traj_, truth_, map_, log_, plot_});
        }
        if (!points_.empty() && points_ == report_) throw UsageError("--points and --map-report name the same file");
        json_ = args.has("json");
    }
    int run() override {
        const auto e = loc::evaluate_trajectory(traj_, truth_);
        // A simulated log with faults says which and where (lanemap-log.json beside the truth).
        nlohmann::ordered_json faults;
        if (const fs::path marker = fs::path(truth_).parent_path() / loc::kLogMarker; fs::is_regular_file(marker)) {
            std::ifstream mf(marker);
            const auto mj = nlohmann::ordered_json::parse(mf, nullptr, false);
            if (mj.is_object() && mj.contains("faults") && mj["faults"].is_object()) faults = loc::fault_figures(e, mj["faults"]);
        }
        if (!plot_.empty()) loc::plot_evaluation(e, plot_, "lanemap localize: " + fs::path(traj_).filename().string());
        std::optional<loc::DetectionCheck> dc;
        std::vector<loc::CheckedPoint> points;
        if (!log_.empty()) dc = loc::check_detections(map_, log_, truth_, every_, 0.25, points_.empty() ? nullptr : &points);
        std::optional<loc::ErrorStats> after_across;
        if (!map_.empty()) after_across = loc::longitudinal_after_across(e, map_, truth_);
        if (!points_.empty()) write_points(points_, points);
        if (!report_.empty()) write_report(report_, *dc);
        if (json_) {
            nlohmann::ordered_json j{{"frames", e.frames}, {"distance_m", e.distance_m},
                                     {"lateral_m", stats_json(e.lateral)}, {"longitudinal_m", stats_json(e.longitudinal)},
                                     {"heading_deg", stats_json(e.heading_deg)}, {"right_lane", e.right_lane},
                                     {"longitudinal_constrained_m", stats_json(e.longitudinal_constrained)},
                                     {"longitudinal_unconstrained_m", stats_json(e.longitudinal_unconstrained)},
                                     {"icp_used", e.icp_used}, {"diverged_frames", e.diverged}, {"fallbacks", e.fallbacks},
                                     {"lane_moves", e.lane_moves},
                                     {"gnss", {{"lateral_m", stats_json(e.gnss_lateral)}, {"longitudinal_m", stats_json(e.gnss_longitudinal)}, {"right_lane", e.gnss_right_lane}}}};
            j["gnss"]["frames_without_fix"] = e.gnss_without_fix;
            j["gnss"]["rejected_frames"] = e.gnss_rejected_frames;
            j["map_disagrees_frames"] = e.map_disagrees;
            j["map_findings"] = findings_json(e.findings);
            if (after_across) j["longitudinal_after_across_m"] = stats_json(*after_across);
            if (!faults.empty()) j["faults"] = faults;
            if (!plot_.empty()) j["plot"] = plot_;
            if (dc)
                j["detections"] = {{"frames", dc->frames}, {"points_per_frame", dc->points_per_frame}, {"share_within_m", dc->within_m},
                                   {"share_within", dc->share_within}, {"share_within_mapped", dc->share_within_mapped},
                                   {"share_within_map_offset", dc->share_within_map_offset},
                                   {"frames_without_map", dc->frames_without_map}, {"frames_map_off_0_3_m", dc->frames_off(kMapOff)},
                                   {"map_offset_m", {{"median", dc->offset_median}, {"p25", dc->offset_p25}, {"p75", dc->offset_p75},
                                                     {"abs_median", dc->offset_abs_median}, {"points", dc->offset_points}}}};
            std::cout << j.dump(2) << "\n";
            return 0;
        }
        std::printf("%d frames over %.0f m\n", e.frames, e.distance_m);
        std::printf("%-28s %8s %8s %8s\n", "", "RMS", "p95", "max");
        auto line = [](const char* what, const loc::ErrorStats& s, const char* unit) {
            std::printf("%-28s %8.3f %8.3f %8.3f %s\n", what, s.rms, s.p95, s.max, unit);
        };
        line("lateral", e.lateral, "m");
        line("longitudinal", e.longitudinal, "m");
        line("  where the map constrains", e.longitudinal_constrained, "m");
        line("  on straight stretches", e.longitudinal_unconstrained, "m");
        if (after_across) {
            if (after_across->n) line("  after a line across the road", *after_across, "m");
            else std::printf("  no line across the road in view on this drive\n");
        }
        line("heading", e.heading_deg, "deg");
        line("GNSS lateral", e.gnss_lateral, "m");
        line("GNSS longitudinal", e.gnss_longitudinal, "m");
        std::printf("right lane: %.2f %% of frames (GNSS alone: %.2f %%)\n", 100 * e.right_lane, 100 * e.gnss_right_lane);
        std::printf("ICP used on %.1f %% of frames; %d frame(s) over 1 m lateral\n", 100 * e.icp_used, e.diverged);
        if (!e.fallbacks.empty()) {
            std::printf("the prior stood:");
            for (const auto& [why, n] : e.fallbacks) std::printf(" %s %d", why.c_str(), n);
            std::printf("\n");
        }
        if (!e.lane_moves.empty()) {
            std::printf("the pose moved a lane over:");
            for (const auto& [why, n] : e.lane_moves) std::printf(" %s %d", why.c_str(), n);
            std::printf("\n");
        }
        if (e.gnss_without_fix || e.gnss_rejected_frames)
            std::printf("GNSS: %d frame(s) without a fix, %d fix(es) refused as off the prediction\n", e.gnss_without_fix, e.gnss_rejected_frames);
        for (const auto& m : e.findings) std::printf("%s\n", finding_line(m).c_str());
        if (!faults.empty()) std::printf("faults: %s\n", faults.dump().c_str());
        if (dc) {
            std::printf("detections with the true pose: %.0f points per frame, %.1f %% within %.2f m of a map line (%d frame(s) without map)\n",
                        dc->points_per_frame, 100 * dc->share_within, dc->within_m, dc->frames_without_map);
            std::printf("  %.1f %% over the frames with a map line near\n", 100 * dc->share_within_mapped);
            std::printf("  %.1f %% with each frame's points moved onto the map by its median offset (the detector without the map's error)\n",
                        100 * dc->share_within_map_offset);
            std::printf("map lines from the paint (map minus paint, left positive, %d points within 1.5 m): median %+.2f m, quartiles %+.2f / %+.2f m, "
                        "median distance %.2f m\n",
                        dc->offset_points, dc->offset_median, dc->offset_p25, dc->offset_p75, dc->offset_abs_median);
            std::printf("  the map lies more than %.1f m off the paint on %d of %zu frames%s\n", kMapOff, dc->frames_off(kMapOff), dc->frame_offsets.size(),
                        report_.empty() ? " (--map-report lists them)" : "");
        }
        if (!plot_.empty()) std::printf("plot: %s\n", plot_.c_str());
        return 0;
    }

private:
    static void write_points(const std::string& path, const std::vector<loc::CheckedPoint>& points) {
        write_text_file(path, [&](std::FILE* f) {
            std::fprintf(f, "frame,u,v,x,y,strength,map_distance,map_offset\n");
            for (const auto& p : points) {
                std::fprintf(f, "%d,%.2f,%.2f,%.3f,%.3f,%.2f,", p.frame, p.u, p.v, p.x, p.y, p.strength);
                if (p.distance >= 0) std::fprintf(f, "%.3f,%.3f\n", p.distance, p.offset);
                else std::fprintf(f, ",\n");
            }
        });
    }
    /// A map line more than this far from the paint is reported (three times the 0.10 m an OSM map states).
    static constexpr double kMapOff = 0.3;
    static void write_report(const std::string& path, const loc::DetectionCheck& dc) {
        write_text_file(path, [&](std::FILE* f) {
            std::fprintf(f, "frame,lat,lon,s_m,points,map_minus_paint_m,off\n");
            for (const auto& r : dc.frame_offsets) {
                std::fprintf(f, "%d,%.9f,%.9f,%.2f,%d,", r.frame, r.lat, r.lon, r.s, r.points);
                if (std::isnan(r.offset)) std::fprintf(f, ",\n");
                else std::fprintf(f, "%.3f,%d\n", r.offset, std::fabs(r.offset) > kMapOff ? 1 : 0);
            }
        });
    }
    std::string traj_, truth_, plot_, map_, log_, points_, report_;
    int every_ = 1;
    bool json_ = false;
};

} // namespace

std::unique_ptr<Command> make_simulate_command() { return std::make_unique<SimulateCommand>(); }
std::unique_ptr<Command> make_localize_command() { return std::make_unique<LocalizeCommand>(); }
std::unique_ptr<Command> make_evaluate_command() { return std::make_unique<EvaluateCommand>(); }

} // namespace lanemap::cli
