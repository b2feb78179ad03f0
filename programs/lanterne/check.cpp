// lanterne check: a scene and its assets validated without a window.
#include "commands.h"
#include "options.h"
#include "prologue.h"
#include "say.h"

#include "scene/color.h"
#include "scene/framing.h"

#include <cstdio>

namespace lanterne::app {

namespace {

// Real models come in any unit (a chair 7.5 tall, a box 560 wide): the world
// bounds of the scene and of each object, as a scene without a camera is framed
// with them, tell where to put the camera and how large to make the lights.
void print_world_bounds(const Scene& scene) {
    const SceneBounds bounds = world_bounds(scene);
    auto vec = [](const glm::dvec3& v) {
        char text[96];
        std::snprintf(text, sizeof text, "[%.4g, %.4g, %.4g]", v.x, v.y, v.z);
        return std::string(text);
    };
    if (bounds.scene.empty()) {
        say(stdout, "  bounds: nothing to draw\n");
        return;
    }
    const glm::dvec3 size = bounds.scene.max - bounds.scene.min;
    say(stdout, "  bounds: %s to %s (%.4g x %.4g x %.4g)\n", vec(bounds.scene.min).c_str(),
        vec(bounds.scene.max).c_str(), size.x, size.y, size.z);
    constexpr std::size_t listed = 20;
    for (std::size_t i = 0; i < bounds.objects.size() && i < listed; ++i) {
        const WorldBox& o = bounds.objects[i];
        if (!o.empty())
            say(stdout, "    %s: %s to %s\n", scene.objects[i].name.c_str(), vec(o.min).c_str(),
                vec(o.max).c_str());
        else
            say(stdout, "    %s: no triangles\n", scene.objects[i].name.c_str());
    }
    if (bounds.objects.size() > listed)
        say(stdout, "    ... and %zu more objects\n", bounds.objects.size() - listed);
}

} // namespace

int run_check(const std::vector<std::string>& argv) {
    const CommandSpec spec{
        "check",
        "SCENE",
        "Validates a scene and every asset it names (meshes, MTL files, images,\n"
        "custom programs' files) without opening a window. Lists every error.\n"
        "Each image is decoded and freed before the next: the check holds one.\n"
        "Custom ARB programs are read, not compiled: that needs a GL context,\n"
        "and capture and play report their errors.",
        1,
        1,
        {confine_option(), max_image_pixels_option(), max_total_image_pixels_option()}};
    Prologue p("check");
    // Each image decoded, so that a corrupt one is found, and freed before the next:
    // a check holds one image at a time, never the scene's sum.
    if (!p.parse(spec, argv) || !p.load_scene(p.args.positional[0], /*keep_images=*/false))
        return p.status;
    const Scene& scene = p.scene;
    std::size_t triangles = 0;
    for (const Mesh& m : scene.meshes)
        triangles += m.triangle_count();
    say(stdout,
        "%s: ok: %zu objects, %zu lights, %zu materials, %zu textures, %zu meshes "
        "(%zu triangles)\n",
        scene.file.c_str(), scene.objects.size(), scene.lights.size(), scene.materials.size(),
        scene.textures.size(), scene.meshes.size(), triangles);
    print_world_bounds(scene);
    say(stdout, "color: %s\n", describe(scene.color).c_str());
    // How the MTL files were read: only here, so that capture and play stay quiet.
    for (const Diagnostic& note : p.record.notes)
        say(stdout, "  %s\n", note.to_string().c_str());
    return exit_ok;
}

} // namespace lanterne::app
