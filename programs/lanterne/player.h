// The scene the player shows: loaded, watched, and loaded again when any of
// its files changes; a failed load keeps the last good scene and shows why.
#pragma once

#include "args.h"

#include "backend/backend.h"
#include "base/watch.h"
#include "io/io.h"
#include "renderer/renderer.h"
#include "scene/scene.h"

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace lanterne::app {

struct Player {
    std::string scene_path;
    LoadOptions load_options;
    const Args* args = nullptr;   // --quality and --attenuation-size override the scene's
    std::unique_ptr<Scene> scene; // null until a load succeeds
    LoadRecord record;            // of `scene`: the files it is made of
    std::unique_ptr<Renderer> renderer;
    FileWatcher watcher;
    // A file the last load read before it was watched, and that may have changed
    // since: loading once more sees it (and has every file snapshotted first).
    bool load_again = false;
    std::vector<std::string> error; // the last failed load, shown until one succeeds
    // The last good load's warnings, one line each. A load whose warnings differ from
    // the last one's sets warnings_new: the loop then shows them for a while
    // (warnings_until, in glfwGetTime seconds) or until a key is pressed.
    std::vector<std::string> warnings;
    bool warnings_new = false;
    double warnings_until = 0.0;
    // Half the diagonal of the scene's world bounds: flying speed follows the scene's
    // size, whatever its unit.
    double scene_radius = 4.0;

    // The lights and casters whose deep-shadow warning this scene has printed
    // (shadow_overflow_warnings): each once, not every frame.
    std::set<std::string> warned;

    // Loads into a fresh scene and renderer; on failure keeps the last good ones.
    bool reload();
    // Prints the frame's deep-shadow warnings not printed before.
    void warn_of_shadow_overflows(const FrameStats& stats);
};

} // namespace lanterne::app
