#include "cli.hpp"

#include <sstream>
#include <unistd.h>

namespace lanemap::cli {

std::optional<std::string> Args::get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end() || it->second.empty()) return std::nullopt;
    return it->second.back();
}

std::vector<std::string> Args::all(const std::string& name) const {
    auto it = values_.find(name);
    return it == values_.end() ? std::vector<std::string>{} : it->second;
}

Args parse_args(const std::vector<OptionSpec>& specs, const std::vector<std::string>& argv) {
    Args out;
    auto find_long = [&](const std::string& n) -> const OptionSpec* {
        for (const auto& s : specs) {
            if (s.name == n) return &s;
        }
        return nullptr;
    };
    auto find_short = [&](char c) -> const OptionSpec* {
        for (const auto& s : specs) {
            if (s.short_name == c) return &s;
        }
        return nullptr;
    };
    bool options_done = false;
    for (std::size_t i = 0; i < argv.size(); ++i) {
        const std::string& a = argv[i];
        if (options_done || a.size() < 2 || a[0] != '-' || a == "-") {
            out.positional_.push_back(a);
            continue;
        }
        if (a == "--") {
            options_done = true;
            continue;
        }
        const OptionSpec* spec = nullptr;
        std::optional<std::string> inline_value;
        std::string shown = a;
        if (a.rfind("--", 0) == 0) {
            std::string n = a.substr(2);
            if (auto eq = n.find('='); eq != std::string::npos) {
                inline_value = n.substr(eq + 1);
                n = n.substr(0, eq);
                shown = "--" + n;
            }
            spec = find_long(n);
        } else if (a.size() == 2) {
            spec = find_short(a[1]);
        } else {
            spec = find_short(a[1]);
            if (spec && !spec->metavar.empty()) inline_value = a.substr(2);
            else spec = nullptr;
        }
        if (!spec) throw UsageError("unknown option '" + shown + "' (see --help)");
        auto& slot = out.values_[spec->name];
        if (!slot.empty() && !spec->repeatable) throw UsageError("option '--" + spec->name + "' given twice");
        if (spec->metavar.empty()) {
            if (inline_value) throw UsageError("option '--" + spec->name + "' takes no value");
            slot.push_back("1");
            continue;
        }
        if (!inline_value) {
            if (i + 1 >= argv.size()) throw UsageError("option '--" + spec->name + "' needs a value (" + spec->metavar + ")");
            inline_value = argv[++i];
        }
        slot.push_back(*inline_value);
    }
    return out;
}

std::string Command::help() const {
    std::ostringstream os;
    const std::string desc = description();
    os << "Usage: lanemap " << name() << " " << synopsis() << "\n\n" << desc << "\n\nOptions:\n";
    auto specs = options();
    specs.push_back({"help", 'h', "", "show this help and exit"});
    for (const auto& s : specs) {
        std::string left = "  ";
        left += s.short_name ? std::string("-") + s.short_name + ", " : "    ";
        left += "--" + s.name;
        if (!s.metavar.empty()) left += " " + s.metavar;
        if (left.size() < 30) left.resize(30, ' ');
        else left += "\n" + std::string(30, ' ');
        os << left << s.help << (s.repeatable ? " (repeatable)" : "") << "\n";
    }
    return os.str();
}

bool show_progress(const Args& args) { return !args.has("quiet") && ::isatty(STDERR_FILENO); }

} // namespace lanemap::cli
