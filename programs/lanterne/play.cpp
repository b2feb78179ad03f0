// lanterne play: a window, input and wall-clock time. The engine renders.
#include "commands.h"
#include "options.h"
#include "play_input.h"
#include "play_status.h"
#include "player.h"
#include "prologue.h"
#include "resources.h"
#include "say.h"
#include "screenshot.h"

#include "backend/backend.h"
#include "gl/context.h"
#include "gl/gl.h"
#include "io/io.h"
#include "scene/framing.h"
#include "scene/state.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>

namespace lanterne::app {

namespace {

namespace fs = std::filesystem;

// Ctrl-C or a polite kill ends the loop, so the player exits cleanly with status 0.
std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) {
    stop_requested = true;
}

const CommandSpec& play_spec() {
    static const CommandSpec spec{
        "play",
        "[SCENE]",
        std::string("Plays a scene in a window (default: configs/tutorial.json).\n"
                    "The scene reloads when any file it is made of changes on disk;\n"
                    "a broken scene opens with its errors shown, and loads once fixed.\n\n") +
            keys_help,
        0,
        1,
        {{"--size", true, false, "window size (default 1280x720)"},
         quality_option(),
         attenuation_size_option(),
         antialias_option(),
         mipmaps_option(),
         light_volumes_option(),
         reversed_depth_option(),
         {"--seconds", true, false, "quit after this many seconds of wall time"},
         {"--screenshots", true, false,
          "save the first N frames as screenshots, as F12 does (for scripted checks)"},
         confine_option(),
         background_option(),
         max_image_pixels_option(),
         max_total_image_pixels_option()}};
    return spec;
}

// Bad input is reported before any window opens.
int check_input(Prologue& p, Player& player, int* width, int* height, double* quit_after,
                int* screenshots) {
    const Args& args = p.args;
    if (!size_from_args(args, "play", width, height))
        return exit_bad_input;
    if (args.has("--seconds") && !parse_double(args.value("--seconds", ""), quit_after)) {
        say(stderr, "lanterne play: --seconds takes a number\n");
        return exit_bad_input;
    }
    if (!whole_option(args, "--screenshots", 0, 1e6, screenshots)) {
        say(stderr, "lanterne play: --screenshots takes a whole number from 0\n");
        return exit_bad_input;
    }
    player.args = &args;
    player.scene_path = args.positional.empty() ? default_scene() : args.positional[0];
    if (!load_options_from_args(args, "play", &player.load_options))
        return exit_bad_input;
    // A scene with errors opens with them on screen and waits for the fix; a path
    // that names nothing is a typo on the command line, not a scene being written,
    // and one outside --confine is not for this player (asked before its existence).
    std::string outside;
    if (!player.load_options.confinement.admits(player.scene_path, &outside)) {
        say(stderr, "lanterne play: %s: %s\n", player.scene_path.c_str(), outside.c_str());
        return exit_bad_input;
    }
    std::error_code ec;
    if (!fs::exists(player.scene_path, ec)) {
        say(stderr, "lanterne play: %s: no such file\n", player.scene_path.c_str());
        return exit_bad_input;
    }
    // The options alone, over no scene: each load applies them over its scene's.
    return p.read_settings() ? exit_ok : p.status;
}

int open_player_window(gl::WindowContext& window, int width, int height) {
    std::string error;
    if (!window.open(width, height, "Lanterne", true, &error)) {
        say(stderr, "lanterne play: %s\n", error.c_str());
        return exit_failure;
    }
    if (std::vector<std::string> missing = missing_gl_capabilities(); !missing.empty()) {
        say(stderr, "lanterne play: the OpenGL driver lacks what the pipeline needs:\n");
        for (const std::string& name : missing)
            say(stderr, "  %s\n", name.c_str());
        return exit_missing_gl;
    }
    return exit_ok;
}

// Until Esc, the window closes, a signal, or `quit_after` seconds (0: never).
// The first `screenshots` frames are saved as F12 saves them.
void play_loop(GLFWwindow* w, Player& player, double quit_after, int screenshots) {
    glfwSwapInterval(1);
    Controls c;
    attach_controls(w, c);
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    double scene_time = 0.0, frame_ms_sum = 0.0;
    double last = glfwGetTime(), started = last, title_at = last, last_poll = last;
    int frames_counted = 0;
    FrameTiming timing;
    while (!glfwWindowShouldClose(w) && !stop_requested) {
        glfwPollEvents();
        double now = glfwGetTime();
        double dt = std::min(now - last, 0.25); // a stall must not fling the camera
        last = now;
        if (quit_after > 0.0 && now - started >= quit_after)
            break;
        if (!c.paused)
            scene_time += dt * c.time_scale;
        // Comparing snapshots is a stat per file: four times a second costs nothing.
        if (c.want_reload || player.load_again || now - last_poll > 0.25) {
            last_poll = now;
            if (c.want_reload || player.load_again || !player.watcher.changes().empty())
                player.reload();
            c.want_reload = false;
        }
        int fb_width = 0, fb_height = 0;
        glfwGetFramebufferSize(w, &fb_width, &fb_height);
        gl::RenderTarget::bind_default();
        glViewport(0, 0, fb_width, fb_height);
        FrameStats stats;
        if (player.renderer) {
            CameraState camera =
                c.fly.steer(read_fly_input(w, c), camera_at(player.scene->camera, scene_time),
                            c.speed_radii * player.scene_radius, dt);
            // Planes the scene does not give follow the bounds from where the user flies.
            fit_depth_range(player.scene->camera, camera);
            if (player.scene->default_light) {
                // The default light is a headlight: it goes where the user flies too.
                Light& headlight = player.scene->lights.front();
                headlight.motion = {};
                headlight.position = camera.position;
            }
            if (c.want_camera_printed) {
                say(stdout, "%s\n", camera_json(camera).c_str());
                std::fflush(stdout);
                c.want_camera_printed = false;
            }
            stats = player.renderer->render({camera, fb_width, fb_height, scene_time}, c.toggles);
            player.warn_of_shadow_overflows(stats);
        } else {
            // Nothing loaded yet: the errors on black, until the files are fixed.
            glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        }
        update_warnings(player, c, now);
        draw_overlay(player, c, timing, scene_time, fb_width, fb_height);
        if (c.want_screenshot || screenshots > 0) {
            save_screenshot(fb_width, fb_height);
            c.want_screenshot = false;
            screenshots = std::max(screenshots - 1, 0);
        }
        glfwSwapBuffers(w);
        frame_ms_sum += dt * 1000.0;
        ++frames_counted;
        if (now - title_at > 0.5) {
            timing = {frame_ms_sum / frames_counted, stats};
            show_title(w, player, c, timing, scene_time);
            title_at = now;
            frame_ms_sum = 0.0;
            frames_counted = 0;
        }
    }
}

} // namespace

int run_play(const std::vector<std::string>& argv) {
    Prologue p("play");
    if (!p.parse(play_spec(), argv))
        return p.status;
    int width = 1280, height = 720;
    double quit_after = 0.0;
    int screenshots = 0;
    Player player;
    int status = check_input(p, player, &width, &height, &quit_after, &screenshots);
    if (status != exit_ok)
        return status;
    gl::WindowContext window;
    if ((status = open_player_window(window, width, height)) != exit_ok)
        return status;
    player.reload(); // a broken scene shows its errors and waits for the fix
    say_text(stderr, std::string(keys_help) + "\n");
    play_loop(window.handle(), player, quit_after, screenshots);
    return exit_ok;
}

} // namespace lanterne::app
