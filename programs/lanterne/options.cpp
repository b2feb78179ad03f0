#include "options.h"
#include "say.h"

#include "base/diagnostics.h"

#include <climits>
#include <cstdio>

namespace lanterne::app {

const OptionSpec& disable_option() {
    static const OptionSpec option{
        "--disable", true, false,
        "leave parts out: specular,parallax,attenuation,emissive,normal,shadows"};
    return option;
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

const OptionSpec& antialias_option() {
    static const OptionSpec option{
        "--antialias", true, false,
        "N: multisampling, 1 (off), 2, 4 or 8 samples per pixel (default: the scene's,\n"
        "                          else 1); the reference supersamples at the GL's positions"};
    return option;
}

bool antialias_from_args(const Args& args, int* samples, std::string* error) {
    if (!args.has("--antialias"))
        return true;
    int n = 0;
    if (!whole_option(args, "--antialias", 1, antialias_max, &n) || !valid_antialias(n)) {
        *error = "--antialias: expected 1, 2, 4 or 8 samples per pixel, got \"" +
                 args.value("--antialias", "") + "\"";
        return false;
    }
    *samples = n;
    return true;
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

const OptionSpec& reversed_depth_option() {
    static const OptionSpec option{
        "--reversed-depth", true, false,
        "auto (default): a frame whose far / near exceeds 16384 lays reversed depth in a\n"
        "                          32-bit float depth buffer; on: every frame; off: 24-bit depth"};
    return option;
}

bool parse_reversed_depth(const std::string& name, RenderSettings* settings) {
    using RD = RenderSettings::ReversedDepth;
    if (name == "auto")
        settings->reversed_depth = RD::Auto;
    else if (name == "on")
        settings->reversed_depth = RD::On;
    else if (name == "off")
        settings->reversed_depth = RD::Off;
    else
        return false;
    return true;
}

bool parse_mipmaps(const std::string& name, RenderSettings* settings) {
    if (name != "auto" && name != "on" && name != "off")
        return false;
    settings->mipmaps = name != "off";
    settings->mipmaps_where_minified = name == "auto";
    settings->mipmaps_chosen = true;
    return true;
}

const char* mipmaps_name(const RenderSettings& settings) {
    return !samples_mipmaps(settings) ? "off" : settings.mipmaps_where_minified ? "auto" : "on";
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
    if (args.has("--reversed-depth") &&
        !parse_reversed_depth(args.value("--reversed-depth", ""), settings)) {
        *error = "--reversed-depth: expected auto, on or off, got \"" +
                 args.value("--reversed-depth", "") + "\"";
        return false;
    }
    if (!antialias_from_args(args, &settings->antialias, error))
        return false;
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

const OptionSpec& max_total_image_pixels_option() {
    static const OptionSpec option{"--max-total-image-pixels", true, false,
                                   "N: refuse a scene whose images decode to more than N pixels\n"
                                   "                          together (default " +
                                       std::to_string(kMaxSceneImagePixels) +
                                       ", 1 GiB as RGBA; at most " + std::to_string(INT_MAX) + ")"};
    return option;
}

namespace {

// `flag` N, a whole number from 1 to `most`, into `pixels` when given; false, after
// saying why, when it is not one.
bool read_pixel_limit(const Args& args, const char* command, const char* flag, int most,
                      long long* pixels) {
    if (!args.has(flag))
        return true;
    int value = 0;
    if (!parse_whole(args.value(flag, ""), 1, most, &value)) {
        say(stderr, "lanterne %s: %s: expected a whole number from 1 to %d, got \"%s\"\n", command,
            flag, most, args.value(flag, ""));
        return false;
    }
    *pixels = value;
    return true;
}

} // namespace

bool load_options_from_args(const Args& args, const char* command, LoadOptions* options) {
    *options = LoadOptions{};
    if (!read_pixel_limit(args, command, "--max-total-image-pixels", INT_MAX,
                          &options->max_total_image_pixels) ||
        !read_pixel_limit(args, command, "--max-image-pixels", kMaxImagePixelsFlag,
                          &options->max_image_pixels) ||
        !background_from_args(args, command, options))
        return false;
    if (!args.has("--confine"))
        return true;
    const std::string folder = args.value("--confine", "");
    std::string error;
    if (Confinement::create(folder, &options->confinement, &error))
        return true;
    say(stderr, "lanterne %s: --confine: cannot confine to \"%s\": %s\n", command, folder.c_str(),
        error.c_str());
    return false;
}

bool toggles_from_args(const Args& args, const char* command, RenderToggles* toggles) {
    std::string error;
    if (!args.has("--disable") || parse_disabled(args.value("--disable", ""), toggles, &error))
        return true;
    say(stderr, "lanterne %s: --disable: %s\n", command, error.c_str());
    return false;
}

ReferenceOptions reference_options(const RenderToggles& toggles) {
    ReferenceOptions options;
    options.specular = toggles.specular;
    options.parallax = toggles.parallax;
    options.attenuation = toggles.attenuation;
    options.emissive = toggles.emissive;
    options.normal_maps = toggles.normal_maps;
    options.shadows = toggles.shadows;
    return options;
}

} // namespace lanterne::app
