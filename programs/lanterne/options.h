// The options several commands share, and what they set: the render settings
// over the scene's own, the parts of the lighting left out, the load options.
#pragma once

#include "args.h"

#include "frontend/frontend.h"
#include "io/io.h"
#include "reference/reference.h"
#include "scene/scene.h"

#include <string>

namespace lanterne::app {

// --quality, --attenuation-size, --mipmaps, --light-volumes and --reversed-depth, over
// the scene's own settings.
const OptionSpec& quality_option();
const OptionSpec& attenuation_size_option();
const OptionSpec& mipmaps_option();
// --antialias N: 1, 2, 4 or 8 samples per pixel into `samples` (kept when absent);
// false with `error` on another value.
const OptionSpec& antialias_option();
bool antialias_from_args(const Args& args, int* samples, std::string* error);
const OptionSpec& light_volumes_option();
// "auto", "on" or "off" into RenderSettings::light_volumes; false on another name.
bool parse_light_volumes(const std::string& name, RenderSettings* settings);
const char* light_volumes_name(const RenderSettings& settings);
const OptionSpec& reversed_depth_option();
// "auto", "on" or "off" into RenderSettings::reversed_depth; false on another name.
bool parse_reversed_depth(const std::string& name, RenderSettings* settings);
// "auto", "on" or "off" into RenderSettings::mipmaps and mipmaps_where_minified;
// false on another name. mipmaps_name: the setting's name back.
bool parse_mipmaps(const std::string& name, RenderSettings* settings);
const char* mipmaps_name(const RenderSettings& settings);
bool settings_from_args(const Args& args, const Scene& scene, RenderSettings* settings,
                        std::string* error);

// --disable: "specular,parallax" -> toggles with those parts off.
const OptionSpec& disable_option();
// False on an unknown name.
bool parse_disabled(const std::string& list, RenderToggles* toggles, std::string* error);
// --disable's parts into `toggles`, which keep theirs when it is absent; false
// after printing what is wrong with it.
bool toggles_from_args(const Args& args, const char* command, RenderToggles* toggles);
// The reference leaves out the same parts of the equation as the toggles.
ReferenceOptions reference_options(const RenderToggles& toggles);

// --confine DIR, on every command that loads a scene or a capture script.
const OptionSpec& confine_option();
// --max-image-pixels N, beside it.
const OptionSpec& max_image_pixels_option();
// --max-total-image-pixels N: the budget of the scene's images together.
const OptionSpec& max_total_image_pixels_option();
// The load options the arguments give (--confine, --max-image-pixels,
// --max-total-image-pixels); false after
// printing what is wrong with them (a folder that does not exist, a bad number).
bool load_options_from_args(const Args& args, const char* command, LoadOptions* options);

// --background R,G,B (linear, >= 0) or #rrggbb (sRGB-encoded), on play, capture,
// reference and bench: LoadOptions::background, applied by the load.
const OptionSpec& background_option();
// False on anything else.
bool parse_background(const std::string& text, glm::vec3* color);
// --background into `options` when given; false after saying what is wrong.
bool background_from_args(const Args& args, const char* command, LoadOptions* options);

} // namespace lanterne::app
