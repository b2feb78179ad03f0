// The command line of every command: options declared, parsed, and read as
// numbers, sizes and file names.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lanterne::app {

enum Exit { exit_ok = 0, exit_failure = 1, exit_bad_input = 2, exit_missing_gl = 3 };

struct OptionSpec {
    std::string name; // "--size"
    bool takes_value = false;
    bool repeatable = false;
    std::string help;
};

struct CommandSpec {
    std::string name;
    // The positional arguments alone ("SCENE", "[SCENE]"): the usage line adds every
    // option of `options` (usage_line), so that it cannot leave one out.
    std::string usage;
    std::string summary;
    int min_positional = 0, max_positional = 1;
    std::vector<OptionSpec> options;
};

struct Args {
    std::vector<std::string> positional;
    std::map<std::string, std::vector<std::string>> values; // option -> values given
    bool help = false;

    bool has(const std::string& option) const { return values.count(option) != 0; }
    std::string value(const std::string& option, const std::string& fallback) const;
    std::vector<std::string> all(const std::string& option) const;
};

// Parses `argv` against `spec`. Unknown options are errors that name the closest
// known one. Returns nullopt when the command is done: after printing the errors
// to stderr (`exit_status` = exit_bad_input) or the help to stdout (exit_ok).
std::optional<Args> parse_args(const CommandSpec& spec, const std::vector<std::string>& argv,
                               int* exit_status);
std::string help_text(const CommandSpec& spec);
// "lanterne NAME ARGS [--opt VALUE]...", every option of the table, wrapped at 80
// columns; what help_text and the argument errors print after "usage: ".
std::string usage_line(const CommandSpec& spec);
// The placeholder of an option's value: the help's first word when it is one
// ("WxH", "N", "DIR:", "A-B"), else VALUE.
std::string value_name(const OptionSpec& option);

bool parse_size(const std::string& text, int* width, int* height);
// --size WxH into width and height, which keep their defaults when it is absent;
// false after printing what is wrong with it.
bool size_from_args(const Args& args, const char* command, int* width, int* height);
bool parse_double(const std::string& text, double* value);
// A whole number in [lo, hi] ("3", "3.0", "3e0"); false, `value` untouched, otherwise.
bool parse_whole(const std::string& text, double lo, double hi, int* value);
// `option`'s value through parse_whole; true, `value` keeping its default, when
// the option is absent. Every whole-number option is checked here.
bool whole_option(const Args& args, const std::string& option, double lo, double hi, int* value);
// Whether `path` ends in `extension` (".png"), in any case: outputs are written
// in the format their name says or refused.
bool has_extension(const std::string& path, const std::string& extension);

} // namespace lanterne::app
