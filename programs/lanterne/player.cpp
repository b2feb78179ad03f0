#include "player.h"
#include "say.h"

#include "options.h"

#include "base/files.h"
#include "scene/framing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace lanterne::app {

bool Player::reload() {
    // Snapshots before reading: an edit saved while this load runs is seen after it.
    const auto started = std::chrono::system_clock::now();
    watcher.confine(load_options.confinement);
    watcher.rearm();
    auto next = std::make_unique<Scene>();
    Diagnostics diag;
    LoadRecord next_record;
    *next = load_scene(scene_path, diag, load_options, &next_record);
    std::unique_ptr<Renderer> next_renderer;
    RenderSettings settings;
    std::string error_text;
    if (diag.empty() && !settings_from_args(*args, *next, &settings, &error_text))
        diag.error(scene_path, "", error_text);
    if (diag.empty())
        next_renderer = Renderer::create(*next, settings, diag);
    // A failed load watches what it read and what the scene still shown uses.
    std::vector<std::string> files = scene_files(*next, next_record);
    if (!diag.empty() && scene)
        for (const std::string& f : scene_files(*scene, record))
            files.push_back(f);
    // Confined, a file that resolves outside the folder is watched by its name alone
    // (FileWatcher::confine): nothing outside decides when the scene reloads, and it
    // reloads when the file comes back inside.
    load_again = false;
    for (const std::string& f : watcher.watch(files))
        load_again = load_again || (load_options.confinement.admits(f, nullptr) &&
                                    may_have_changed_since(identify(f), started));
    say_text(stderr, diag.warnings_to_string());
    if (!diag.empty()) {
        say_text(stderr, diag.to_string().c_str());
        const std::string count = std::to_string(diag.size()) + " error(s)";
        if (scene) {
            say(stderr, "lanterne play: scene not reloaded, keeping the last good one\n");
            error = {"scene not reloaded: " + count + ", keeping the last good scene"};
        } else {
            say(stderr, "lanterne play: scene not loaded, waiting for a fix\n");
            error = {"scene not loaded: " + count + "; it loads when the files are fixed"};
        }
        for (const Diagnostic& d : diag.items())
            error.push_back(d.to_string());
        return false;
    }
    renderer.reset(); // before the scene it points to
    scene = std::move(next);
    record = std::move(next_record);
    renderer = std::move(next_renderer);
    error.clear();
    warned.clear();
    std::vector<std::string> said;
    for (const Diagnostic& d : diag.warnings())
        said.push_back(d.to_string());
    warnings_new = said != warnings && !said.empty();
    warnings = std::move(said);
    const WorldBox bounds = world_bounds(*scene).scene;
    const double radius = bounds.empty() ? 0.0 : glm::length(bounds.max - bounds.min) * 0.5;
    scene_radius = radius > 0.0 && std::isfinite(radius) ? radius : 4.0;
    say(stderr, "lanterne play: loaded %s\n", scene_path.c_str());
    return true;
}

void Player::warn_of_shadow_overflows(const FrameStats& stats) {
    if (stats.shadow_overflows == 0)
        return;
    // Once per light and caster, whatever depth later frames find.
    FrameStats unsaid;
    for (const LightStats& light : stats.lights) {
        LightStats& out = unsaid.lights.emplace_back();
        out.name = light.name;
        for (const ShadowOverflow& o : light.shadow_overflows)
            if (warned.insert(light.name + "\n" + std::to_string(o.object)).second)
                out.shadow_overflows.push_back(o);
    }
    Diagnostics diag;
    shadow_overflow_warnings(*scene, unsaid, diag);
    for (const Diagnostic& d : diag.warnings())
        say(stderr, "lanterne play: warning: %s\n", d.to_string().c_str());
}

} // namespace lanterne::app
