// lanemap: one CLI, one subcommand per job. Exceptions become "lanemap: error: ..." and exit codes:
// 0 success, 1 bad input or usage (or a failed check), 2 internal error.
#include "cli.hpp"
#include "lanemap/map/store.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <malloc.h>
#include <iostream>
#include <new>

namespace {

void print_overview(std::ostream& os, const std::vector<std::unique_ptr<lanemap::cli::Command>>& cmds) {
    os << "Usage: lanemap COMMAND [ARGS]\n\n"
          "Lane-marking maps from OpenStreetMap. Commands:\n";
    std::size_t width = 0;
    for (const auto& c : cmds) width = std::max(width, c->name().size());
    for (const auto& c : cmds) {
        std::string d = c->description();
        d = d.substr(0, d.find('\n'));
        std::string n = "  " + c->name();
        n.resize(width + 4, ' ');
        os << n << d << "\n";
    }
    os << "\n'lanemap COMMAND --help' describes one command. Data derived from OpenStreetMap is\n"
          "© OpenStreetMap contributors (ODbL).\n";
}

} // namespace

int main(int argc, char** argv) {
    using namespace lanemap::cli;
    // glibc grows and trims the heap in small steps by default; generating a country makes hundreds of
    // megabytes of short-lived allocations, and larger steps save about a tenth of the run time.
    mallopt(M_TOP_PAD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 128 << 20);
    auto cmds = all_commands();
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
        std::strcmp(argv[1], "help") == 0) {
        if (argc >= 3 && std::strcmp(argv[1], "help") == 0) {
            for (const auto& c : cmds) {
                if (c->name() == argv[2]) {
                    std::cout << c->help();
                    return 0;
                }
            }
        }
        print_overview(argc < 2 ? std::cerr : std::cout, cmds);
        return argc < 2 ? 1 : 0;
    }
    if (std::strcmp(argv[1], "--version") == 0) {
        std::cout << "lanemap " << lanemap::library_version() << " (schema " << lanemap::latest_schema_version()
                  << ")\n";
        return 0;
    }
    const std::string name = argv[1];
    for (const auto& c : cmds) {
        if (c->name() != name) continue;
        std::vector<std::string> args(argv + 2, argv + argc);
        for (const auto& a : args) {
            if (a == "--help" || a == "-h") {
                std::cout << c->help();
                return 0;
            }
        }
        try {
            auto specs = c->options();
            c->setup(parse_args(specs, args));
            return c->run();
        } catch (const lanemap::Interrupted& e) {
            std::cerr << "lanemap: error: " << e.what() << "\n";
            return 130;
        } catch (const lanemap::Error& e) {
            std::cerr << "lanemap: error: " << e.what() << "\n";
            return 1;
        } catch (const std::filesystem::filesystem_error& e) {
            // A path the system refuses (too long, no permission, not a directory): the user's to fix.
            std::cerr << "lanemap: error: " << e.code().message() << ": '" << lanemap::printable(e.path1().string(), 120) << "'\n";
            return 1;
        } catch (const std::bad_alloc&) {
            std::cerr << "lanemap: error: out of memory\n";
            return 2;
        } catch (const std::exception& e) {
            std::cerr << "lanemap: error: internal: " << e.what() << "\n";
            return 2;
        }
    }
    std::cerr << "lanemap: error: unknown command '" << name << "' (see lanemap --help)\n";
    return 1;
}
