#include "args.h"
#include "say.h"

#include "base/diagnostics.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace lanterne::app {

std::string Args::value(const std::string& option, const std::string& fallback) const {
    auto found = values.find(option);
    return found == values.end() || found->second.empty() ? fallback : found->second.back();
}

std::vector<std::string> Args::all(const std::string& option) const {
    auto found = values.find(option);
    return found == values.end() ? std::vector<std::string>{} : found->second;
}

std::string value_name(const OptionSpec& option) {
    const std::string& help = option.help;
    std::size_t end = help.find_first_of(": ,(\n");
    std::string word = help.substr(0, end);
    bool upper = false, plain = !word.empty();
    for (char c : word) {
        upper = upper || (c >= 'A' && c <= 'Z');
        plain = plain && ((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == 'x' ||
                          c == '-' || c == '.' || c == '_' || c == '|');
    }
    return upper && plain ? word : "VALUE";
}

std::string usage_line(const CommandSpec& spec) {
    const std::size_t width = 80, indent = 7; // under "usage: "
    std::string out = "lanterne " + spec.name;
    if (!spec.usage.empty())
        out += " " + spec.usage;
    std::size_t column = indent + out.size();
    for (const OptionSpec& o : spec.options) {
        std::string word = "[" + o.name + (o.takes_value ? " " + value_name(o) : "") + "]" +
                           (o.repeatable ? "..." : "");
        if (column + 1 + word.size() > width) {
            out += "\n" + std::string(indent, ' ');
            column = indent;
        } else {
            out += " ";
            ++column;
        }
        out += word;
        column += word.size();
    }
    return out;
}

std::string help_text(const CommandSpec& spec) {
    std::string out = "usage: " + usage_line(spec) + "\n\n" + spec.summary + "\n";
    if (!spec.options.empty()) {
        out += "\noptions:\n";
        for (const OptionSpec& o : spec.options) {
            std::string left = "  " + o.name + (o.takes_value ? " " + value_name(o) : "");
            left.resize(std::max<std::size_t>(left.size() + 2, 26), ' ');
            out += left + o.help + "\n";
        }
    }
    out += "  --help                  show this help\n";
    return out;
}

std::optional<Args> parse_args(const CommandSpec& spec, const std::vector<std::string>& argv,
                               int* exit_status) {
    *exit_status = exit_bad_input;
    Args args;
    std::vector<std::string> errors;
    std::vector<std::string> names;
    for (const OptionSpec& o : spec.options)
        names.push_back(o.name);
    for (std::size_t i = 0; i < argv.size(); ++i) {
        const std::string& a = argv[i];
        if (a == "--help" || a == "-h") {
            args.help = true;
            continue;
        }
        if (a.size() > 1 && a[0] == '-') {
            std::string name = a, inline_value;
            bool has_inline = false;
            if (auto eq = a.find('='); eq != std::string::npos) {
                name = a.substr(0, eq);
                inline_value = a.substr(eq + 1);
                has_inline = true;
            }
            auto spec_it = std::find_if(spec.options.begin(), spec.options.end(),
                                        [&](const OptionSpec& o) { return o.name == name; });
            if (spec_it == spec.options.end()) {
                std::string guess = closest_match(name, names);
                errors.push_back("unknown option " + name +
                                 (guess.empty() ? "" : "; did you mean " + guess + "?"));
                continue;
            }
            std::string value;
            if (spec_it->takes_value) {
                if (has_inline) {
                    value = inline_value;
                } else if (i + 1 < argv.size()) {
                    value = argv[++i];
                } else {
                    errors.push_back(name + " needs a value");
                    continue;
                }
            } else if (has_inline) {
                errors.push_back(name + " takes no value");
                continue;
            }
            auto& slot = args.values[name];
            if (!slot.empty() && !spec_it->repeatable)
                errors.push_back(name + " given more than once");
            slot.push_back(value);
            continue;
        }
        args.positional.push_back(a);
    }
    if (args.help) {
        say_text(stdout, help_text(spec).c_str());
        *exit_status = exit_ok;
        return std::nullopt;
    }
    int n = static_cast<int>(args.positional.size());
    if (n < spec.min_positional)
        errors.push_back("missing argument: " + spec.usage);
    if (n > spec.max_positional)
        errors.push_back("unexpected argument \"" + args.positional.back() + "\"");
    if (!errors.empty()) {
        for (const std::string& e : errors)
            say(stderr, "lanterne %s: %s\n", spec.name.c_str(), e.c_str());
        say_text(stderr, "usage: " + usage_line(spec) + " (see --help)\n");
        return std::nullopt;
    }
    return args;
}

bool parse_size(const std::string& text, int* width, int* height) {
    std::size_t x = text.find_first_of("xX");
    int w = 0, h = 0;
    if (x == std::string::npos || !parse_whole(text.substr(0, x), 1, 16384, &w) ||
        !parse_whole(text.substr(x + 1), 1, 16384, &h))
        return false;
    *width = w;
    *height = h;
    return true;
}

bool size_from_args(const Args& args, const char* command, int* width, int* height) {
    if (!args.has("--size") || parse_size(args.value("--size", ""), width, height))
        return true;
    say(stderr, "lanterne %s: --size: expected WxH such as 640x480, got \"%s\"\n", command,
        args.value("--size", "").c_str());
    return false;
}

bool parse_double(const std::string& text, double* value) {
    if (text.empty())
        return false;
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(text.c_str(), &end);
    if (*end != '\0' || errno == ERANGE || !std::isfinite(v))
        return false;
    *value = v;
    return true;
}

bool parse_whole(const std::string& text, double lo, double hi, int* value) {
    double v = 0;
    if (!parse_double(text, &v) || v != std::floor(v) || v < lo || v > hi)
        return false;
    *value = static_cast<int>(v);
    return true;
}

bool whole_option(const Args& args, const std::string& option, double lo, double hi, int* value) {
    return !args.has(option) || parse_whole(args.value(option, ""), lo, hi, value);
}

bool has_extension(const std::string& path, const std::string& extension) {
    if (path.size() < extension.size())
        return false;
    return std::equal(extension.begin(), extension.end(), path.end() - extension.size(),
                      [](char a, char b) {
                          return std::tolower(static_cast<unsigned char>(a)) ==
                                 std::tolower(static_cast<unsigned char>(b));
                      });
}

} // namespace lanterne::app
