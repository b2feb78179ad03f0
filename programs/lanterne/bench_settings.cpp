// lanterne bench: the settings it measures, every tier and its antialiased rows, or
// with --modes the economy and filtering modes of the scene's own tier.
#include "bench.h"
#include "options.h"
#include "resources.h"
#include "say.h"

#include "gl/gl.h"

#include <cstdio>

namespace lanterne::app {

// Every tier, and every attenuation size of the tutorial tier.
bool build_settings(const Scene& scene, const Bench& b, std::vector<Setting>& settings) {
    auto add = [&](Quality quality, int size, int samples = 1) {
        Setting s;
        s.settings.antialias = samples;
        s.settings.light_volumes = b.light_volumes;
        s.settings.reversed_depth = b.reversed_depth;
        s.settings.quality = quality;
        s.settings.attenuation_size = size;
        s.timed = build_renderer(scene, s.settings);
        RenderSettings comparable = s.settings;
        comparable.mipmaps = false;
        s.comparable = build_renderer(scene, comparable);
        s.row.tier = quality_name(quality);
        s.row.attenuation_size = tier_attenuation_size(s.settings);
        s.row.antialias = s.timed ? s.timed->settings().antialias : samples;
        settings.push_back(std::move(s));
        return bool(settings.back().timed && settings.back().comparable);
    };
    bool built = add(Quality::Fast, 0);
    for (int size : {16, 32, 64, 128})
        built = add(Quality::Tutorial, size) && built;
    built = add(Quality::Precise, 0) && built;
    // Antialiasing's cost and error: the default tier multisampled (--antialias N:
    // that count alone), timed among the tiers' frames.
    for (int samples : b.antialias)
        if (samples > 1 && gl::supported_samples(samples) < samples)
            say(stderr, "lanterne bench: no aa%d row: GL_MAX_SAMPLES is %d\n", samples,
                gl::max_samples());
        else if (samples > 1)
            built = add(Quality::Fast, 0, samples) && built;
    return built;
}

// --modes: the scene's own tier, with the economy in each --mipmaps setting, and the
// tutorial tier without it (naive) with and without mipmaps; the last is the
// tutorial's pipeline.
bool build_mode_settings(const Scene& scene, const Bench& b, std::vector<Setting>& settings) {
    const struct {
        bool economy;
        const char* mipmaps;
    } modes[] = {{true, "auto"}, {true, "on"}, {true, "off"}, {false, "on"}, {false, "off"}};
    bool built = true;
    for (const auto& mode : modes) {
        Setting s;
        s.settings = settings_of(scene);
        s.settings.light_volumes = b.light_volumes;
        s.settings.reversed_depth = b.reversed_depth;
        s.settings.economy = mode.economy;
        if (!mode.economy) { // the tutorial's pipeline, whatever the scene's tier
            s.settings.quality = Quality::Tutorial;
            s.settings.attenuation_size = 0;
        }
        parse_mipmaps(mode.mipmaps, &s.settings);
        s.timed = build_renderer(scene, s.settings);
        s.row.tier = quality_name(s.settings.quality);
        s.row.attenuation_size = tier_attenuation_size(s.settings);
        s.row.mode = mode.economy ? "economy" : "naive";
        s.row.mipmaps = mode.mipmaps;
        built = bool(s.timed) && built;
        settings.push_back(std::move(s));
    }
    return built;
}

} // namespace lanterne::app
