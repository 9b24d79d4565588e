#pragma once
// The `lanemap` command-line framework: option specs, parsing, help text, the Command interface
// (osmium-tool style: setup() parses and validates, run() works).
#include "lanemap/map/error.hpp"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lanemap::cli {

/// A usage mistake: unknown option, missing argument. Exit code 1 like any bad input.
class UsageError : public InputError {
public:
    using InputError::InputError;
};

struct OptionSpec {
    std::string name;       ///< long name without dashes, e.g. "output"
    char short_name = 0;    ///< e.g. 'o', 0 for none
    std::string metavar;    ///< value placeholder, empty for a flag
    std::string help;
    bool repeatable = false;
};

class Args {
public:
    bool has(const std::string& name) const { return values_.count(name) > 0; }
    std::optional<std::string> get(const std::string& name) const;
    std::vector<std::string> all(const std::string& name) const;
    const std::vector<std::string>& positional() const { return positional_; }

private:
    friend Args parse_args(const std::vector<OptionSpec>&, const std::vector<std::string>&);
    std::map<std::string, std::vector<std::string>> values_;
    std::vector<std::string> positional_;
};

/// Parses --name VALUE, --name=VALUE, -n VALUE and flags; "--" ends options. Throws UsageError.
Args parse_args(const std::vector<OptionSpec>& specs, const std::vector<std::string>& argv);

class Command {
public:
    virtual ~Command() = default;
    virtual std::string name() const = 0;
    virtual std::string synopsis() const = 0;    ///< "INPUT -o MAP.sqlite [OPTIONS]"
    virtual std::string description() const = 0; ///< one line for the command list, then details
    virtual std::vector<OptionSpec> options() const = 0;
    /// Parses and validates; throws UsageError/InputError.
    virtual void setup(const Args& args) = 0;
    /// Does the work; returns the exit code.
    virtual int run() = 0;

    std::string help() const;
};

std::vector<std::unique_ptr<Command>> all_commands();

/// True when stderr is a terminal (progress bars) and the user did not ask for --quiet.
bool show_progress(const Args& args);

} // namespace lanemap::cli
