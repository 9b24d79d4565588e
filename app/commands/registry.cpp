// The factory of subcommands, in the order `lanemap --help` lists them.
#include "../cli.hpp"

namespace lanemap::cli {

std::unique_ptr<Command> make_generate_command();
std::unique_ptr<Command> make_lanes_command();
std::unique_ptr<Command> make_export_command();
std::unique_ptr<Command> make_info_command();
std::unique_ptr<Command> make_validate_command();
std::unique_ptr<Command> make_tiles_command();
std::unique_ptr<Command> make_calibrate_command();
std::unique_ptr<Command> make_detect_command();
std::unique_ptr<Command> make_simulate_command();
std::unique_ptr<Command> make_localize_command();
std::unique_ptr<Command> make_evaluate_command();
std::unique_ptr<Command> make_import_lanelet2_command();
std::unique_ptr<Command> make_compare_command();
std::unique_ptr<Command> make_merge_command();
std::unique_ptr<Command> make_import_kitti_command();
std::unique_ptr<Command> make_import_rosbag_command();

std::vector<std::unique_ptr<Command>> all_commands() {
    std::vector<std::unique_ptr<Command>> out;
    out.push_back(make_generate_command());
    out.push_back(make_lanes_command());
    out.push_back(make_export_command());
    out.push_back(make_info_command());
    out.push_back(make_validate_command());
    out.push_back(make_merge_command());
    out.push_back(make_tiles_command());
    out.push_back(make_calibrate_command());
    out.push_back(make_detect_command());
    out.push_back(make_simulate_command());
    out.push_back(make_localize_command());
    out.push_back(make_evaluate_command());
    out.push_back(make_import_lanelet2_command());
    out.push_back(make_import_kitti_command());
    out.push_back(make_import_rosbag_command());
    out.push_back(make_compare_command());
    return out;
}

} // namespace lanemap::cli
