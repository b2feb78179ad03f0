#include "app.h"

#include "io/io.h"
#include "io/schema.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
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

std::string help_text(const CommandSpec& spec) {
    std::string out =
        "usage: lanterne " + spec.name + " " + spec.usage + "\n\n" + spec.summary + "\n";
    if (!spec.options.empty()) {
        out += "\noptions:\n";
        for (const OptionSpec& o : spec.options) {
            std::string left = "  " + o.name + (o.takes_value ? " VALUE" : "");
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
        std::fputs(help_text(spec).c_str(), stdout);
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
            std::fprintf(stderr, "lanterne %s: %s\n", spec.name.c_str(), e.c_str());
        std::fprintf(stderr, "usage: lanterne %s %s (see --help)\n", spec.name.c_str(),
                     spec.usage.c_str());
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
    std::fprintf(stderr, "lanterne %s: --size: expected WxH such as 640x480, got \"%s\"\n", command,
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

bool parse_disabled(const std::string& list, RenderToggles* toggles, std::string* error) {
    std::size_t start = 0;
    while (start <= list.size()) {
        std::size_t comma = list.find(',', start);
        std::string part =
            list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (part == "specular")
            toggles->specular = false;
        else if (part == "parallax")
            toggles->parallax = false;
        else if (part == "attenuation")
            toggles->attenuation = false;
        else if (part == "emissive")
            toggles->emissive = false;
        else if (part == "normal")
            toggles->normal_maps = false;
        else if (part == "shadows")
            toggles->shadows = false;
        else {
            std::string guess = closest_match(
                part, {"specular", "parallax", "attenuation", "emissive", "normal", "shadows"});
            *error = "unknown part \"" + part + "\" to disable" +
                     (guess.empty() ? "" : "; did you mean \"" + guess + "\"?") +
                     " (specular, parallax, attenuation, emissive, normal, shadows)";
            return false;
        }
        if (comma == std::string::npos)
            break;
        start = comma + 1;
    }
    return true;
}

const OptionSpec& quality_option() {
    static const OptionSpec option{
        "--quality", true, false,
        "fast, tutorial or precise (default: the scene's, else tutorial)"};
    return option;
}

const OptionSpec& attenuation_size_option() {
    static const OptionSpec option{
        "--attenuation-size", true, false,
        "attenuation texture side, " + std::to_string(attenuation_size_min) + " to " +
            std::to_string(attenuation_size_max) + " (default: the tier's)"};
    return option;
}

const OptionSpec& mipmaps_option() {
    static const OptionSpec option{
        "--mipmaps", true, false,
        "auto (default): trilinear where a texture may be minified, bilinear where\n"
        "                          it is magnified all over; on: trilinear everywhere; off:\n"
        "                          bilinear everywhere, the tutorial's (aliases when minified)"};
    return option;
}

const OptionSpec& light_volumes_option() {
    static const OptionSpec option{
        "--light-volumes", true, false,
        "auto (default): a point light whose scissor is at least 32x32 pixels marks the\n"
        "                          pixels inside its sphere in the stencil first and shades\n"
        "                          only those; on: every light; off: the scissor alone"};
    return option;
}

bool parse_light_volumes(const std::string& name, RenderSettings* settings) {
    using LV = RenderSettings::LightVolumes;
    if (name == "auto")
        settings->light_volumes = LV::Auto;
    else if (name == "on")
        settings->light_volumes = LV::On;
    else if (name == "off")
        settings->light_volumes = LV::Off;
    else
        return false;
    return true;
}

const char* light_volumes_name(const RenderSettings& settings) {
    switch (settings.light_volumes) {
    case RenderSettings::LightVolumes::Auto:
        return "auto";
    case RenderSettings::LightVolumes::On:
        return "on";
    case RenderSettings::LightVolumes::Off:
        return "off";
    }
    return "auto";
}

bool parse_mipmaps(const std::string& name, RenderSettings* settings) {
    if (name != "auto" && name != "on" && name != "off")
        return false;
    settings->mipmaps = name != "off";
    settings->mipmaps_where_minified = name == "auto";
    return true;
}

const char* mipmaps_name(const RenderSettings& settings) {
    return !settings.mipmaps ? "off" : settings.mipmaps_where_minified ? "auto" : "on";
}

bool settings_from_args(const Args& args, const Scene& scene, RenderSettings* settings,
                        std::string* error) {
    *settings = settings_of(scene);
    if (args.has("--quality")) {
        std::string name = args.value("--quality", "");
        if (!parse_quality(name, &settings->quality)) {
            std::string guess = closest_match(name, quality_names());
            *error = "--quality: unknown tier \"" + name + "\"" +
                     (guess.empty() ? "" : "; did you mean \"" + guess + "\"?") +
                     " (fast, tutorial, precise)";
            return false;
        }
    }
    if (args.has("--mipmaps") && !parse_mipmaps(args.value("--mipmaps", ""), settings)) {
        *error = "--mipmaps: expected auto, on or off, got \"" + args.value("--mipmaps", "") + "\"";
        return false;
    }
    if (args.has("--light-volumes") &&
        !parse_light_volumes(args.value("--light-volumes", ""), settings)) {
        *error = "--light-volumes: expected auto, on or off, got \"" +
                 args.value("--light-volumes", "") + "\"";
        return false;
    }
    if (args.has("--attenuation-size")) {
        if (!whole_option(args, "--attenuation-size", attenuation_size_min, attenuation_size_max,
                          &settings->attenuation_size)) {
            *error = "--attenuation-size: expected a whole number from " +
                     std::to_string(attenuation_size_min) + " to " +
                     std::to_string(attenuation_size_max) + ", got \"" +
                     args.value("--attenuation-size", "") + "\"";
            return false;
        }
    }
    return true;
}

const OptionSpec& confine_option() {
    static const OptionSpec option{
        "--confine", true, false,
        "DIR: the scene, the capture script and every file they name must be inside DIR\n"
        "                          (after symlinks), else exit 2: for scenes from someone "
        "else"};
    return option;
}

// stb_image refuses an image whose 4-channel size overflows an int.
constexpr int kMaxImagePixelsFlag = INT_MAX / 4;

const OptionSpec& max_image_pixels_option() {
    static const OptionSpec option{"--max-image-pixels", true, false,
                                   "N: refuse images of more than N pixels (default " +
                                       std::to_string(kMaxImagePixels) +
                                       ", 8192x8192;\n                          at most " +
                                       std::to_string(kMaxImagePixelsFlag) + ")"};
    return option;
}

bool load_options_from_args(const Args& args, const char* command, LoadOptions* options) {
    *options = LoadOptions{};
    if (args.has("--max-image-pixels")) {
        int pixels = 0;
        if (!parse_whole(args.value("--max-image-pixels", ""), 1, kMaxImagePixelsFlag, &pixels)) {
            std::fprintf(stderr,
                         "lanterne %s: --max-image-pixels: expected a whole number from 1 to %d, "
                         "got \"%s\"\n",
                         command, kMaxImagePixelsFlag,
                         args.value("--max-image-pixels", "").c_str());
            return false;
        }
        options->max_image_pixels = pixels;
    }
    if (!args.has("--confine"))
        return true;
    const std::string folder = args.value("--confine", "");
    std::string error;
    if (Confinement::create(folder, &options->confinement, &error))
        return true;
    std::fprintf(stderr, "lanterne %s: --confine: cannot confine to \"%s\": %s\n", command,
                 folder.c_str(), error.c_str());
    return false;
}

bool load_scene_or_report(const std::string& path, const LoadOptions& options, Scene& scene,
                          bool print_warnings, LoadRecord* record) {
    Diagnostics diag;
    scene = load_scene(path, diag, options, record);
    if (print_warnings)
        std::fputs(diag.warnings_to_string().c_str(), stderr);
    if (!diag.empty()) {
        std::fputs(diag.to_string().c_str(), stderr);
        std::fprintf(stderr, "lanterne: %zu error%s in %s\n", diag.size(),
                     diag.size() == 1 ? "" : "s", path.c_str());
        return false;
    }
    return true;
}

int run_schema(const std::vector<std::string>& argv) {
    const CommandSpec spec{"schema",
                           "scene|capture",
                           "Print the JSON Schema (draft 2020-12) of scene files or of capture\n"
                           "scripts, the one committed as configs/schema/scene.schema.json and\n"
                           "configs/schema/capture.schema.json.",
                           1,
                           1,
                           {}};
    int status = exit_bad_input;
    std::optional<Args> args = parse_args(spec, argv, &status);
    if (!args)
        return status;
    const std::string& kind = args->positional[0];
    if (kind == "scene" || kind == "capture") {
        std::fputs((kind == "scene" ? scene_schema_text() : capture_schema_text()).c_str(), stdout);
        return exit_ok;
    }
    std::string guess = closest_match(kind, {"scene", "capture"});
    std::fprintf(stderr, "lanterne schema: unknown schema \"%s\"%s (scene, capture)\n",
                 kind.c_str(), guess.empty() ? "" : ("; did you mean \"" + guess + "\"?").c_str());
    return exit_bad_input;
}

} // namespace lanterne::app
