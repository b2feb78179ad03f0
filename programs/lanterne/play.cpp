// lanterne play: a window, input and wall-clock time. The engine renders.
#include "app.h"

#include "backend/backend.h"
#include "base/files.h"
#include "base/watch.h"
#include "gl/gl.h"
#include "io/image_file.h"
#include "io/io.h"
#include "report/report.h"
#include "scene/framing.h"
#include "scene/state.h"

#include <GLFW/glfw3.h>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>

namespace lanterne::app {

namespace {

namespace fs = std::filesystem;

// Ctrl-C or a polite kill ends the loop, so the player exits cleanly with status 0.
std::atomic<bool> stop_requested{false};
extern "C" void request_stop(int) {
    stop_requested = true;
}

// A free-flying camera, taken over from the scene camera on the first move.
struct FlyCamera {
    bool active = false;
    glm::dvec3 position{0.0};
    double yaw = 0.0, pitch = 0.0; // radians; yaw 0 looks down -Z
    // Orbiting turns about the point this far ahead: the scene camera's target when
    // taken over, carried along as the camera flies.
    double orbit_distance = 1.0;

    glm::dvec3 forward() const {
        return {std::cos(pitch) * std::sin(yaw), std::sin(pitch), -std::cos(pitch) * std::cos(yaw)};
    }
    void take_over(const CameraState& from) {
        active = true;
        position = from.position;
        glm::dvec3 d = from.target - from.position;
        double len = glm::length(d);
        d = len > 0.0 ? d / len : glm::dvec3(0, 0, -1);
        orbit_distance = len > 0.0 ? len : 1.0;
        yaw = std::atan2(d.x, -d.z);
        pitch = std::asin(std::clamp(d.y, -1.0, 1.0));
    }
};

struct Player {
    std::string scene_path;
    LoadOptions load_options;
    const Args* args = nullptr;   // --quality and --attenuation-size override the scene's
    std::unique_ptr<Scene> scene; // null until a load succeeds
    LoadRecord record;            // of `scene`
    std::unique_ptr<Renderer> renderer;
    FileWatcher watcher;
    // A file the last load read before it was watched, and that may have changed
    // since: loading once more sees it (and has every file snapshotted first).
    bool load_again = false;
    std::vector<std::string> error; // the last failed load, shown until one succeeds
    // Half the diagonal of the scene's world bounds: flying speed follows the scene's
    // size, whatever its unit.
    double scene_radius = 4.0;

    // Loads into a fresh scene and renderer; on failure keeps the last good ones.
    bool reload() {
        // Snapshots before reading: an edit saved while this load runs is seen after it.
        const auto started = std::chrono::system_clock::now();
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
        // Confined, a file outside the folder is not even watched: nothing outside
        // decides when the scene reloads.
        files.erase(std::remove_if(files.begin(), files.end(),
                                   [&](const std::string& f) {
                                       return !load_options.confinement.admits(f, nullptr);
                                   }),
                    files.end());
        load_again = false;
        for (const std::string& f : watcher.watch(files))
            load_again = load_again || may_have_changed_since(identify(f), started);
        std::fputs(diag.warnings_to_string().c_str(), stderr);
        if (!diag.empty()) {
            std::fputs(diag.to_string().c_str(), stderr);
            const std::string count = std::to_string(diag.size()) + " error(s)";
            if (scene) {
                std::fprintf(stderr,
                             "lanterne play: scene not reloaded, keeping the last good one\n");
                error = {"scene not reloaded: " + count + ", keeping the last good scene"};
            } else {
                std::fprintf(stderr, "lanterne play: scene not loaded, waiting for a fix\n");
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
        const WorldBox bounds = world_bounds(*scene).scene;
        const double radius = bounds.empty() ? 0.0 : glm::length(bounds.max - bounds.min) * 0.5;
        scene_radius = radius > 0.0 && std::isfinite(radius) ? radius : 4.0;
        std::fprintf(stderr, "lanterne play: loaded %s\n", scene_path.c_str());
        return true;
    }
};

// To the millisecond, and numbered when that name is taken (two in one millisecond,
// or a clock set back).
std::string screenshot_name() {
    const auto now = std::chrono::system_clock::now();
    const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
    const long long milliseconds =
        std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() %
        1000;
    char stem[64];
    std::strftime(stem, sizeof stem, "screenshot-%Y%m%d-%H%M%S", std::localtime(&seconds));
    char with_ms[80];
    std::snprintf(with_ms, sizeof with_ms, "%s-%03lld", stem, milliseconds);
    return first_unused_name(with_ms, ".png");
}

void save_screenshot(int width, int height) {
    std::vector<std::uint8_t> pixels(std::size_t(width) * height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    std::vector<std::uint8_t> flipped(pixels.size());
    std::size_t row = std::size_t(width) * 4;
    for (int y = 0; y < height; ++y)
        std::copy_n(pixels.begin() + y * row, row, flipped.begin() + (height - 1 - y) * row);
    std::string name = screenshot_name(), error;
    if (write_png_atomic(name, width, height, 4, flipped.data(), &error))
        std::fprintf(stderr, "lanterne play: saved %s\n", name.c_str());
    else
        std::fprintf(stderr, "lanterne play: %s\n", error.c_str());
}

const char* keys_help =
    "keys: WASD move, Q/E down/up, shift faster, wheel speed,\n"
    "      left drag look, right drag (or Alt + left) orbit the target,\n"
    "      C scene camera, V print the camera as JSON, P pause, +/- time scale,\n"
    "      1 specular, 2 parallax, 3 attenuation, 4 emissive, 5 normal maps, 6 shadows,\n"
    "      L light markers, K light scissors, N normals/tangents/bitangents view,\n"
    "      O status overlay, H help, F12 screenshot, R reload, Esc quit";

const CommandSpec& play_spec() {
    static const CommandSpec spec{
        "play",
        "[SCENE] [--size WxH] [--confine DIR] [--max-image-pixels N]",
        std::string("Plays a scene in a window (default: configs/tutorial.json).\n"
                    "The scene reloads when any file it is made of changes on disk;\n"
                    "a broken scene opens with its errors shown, and loads once fixed.\n\n") +
            keys_help,
        0,
        1,
        {{"--size", true, false, "window size (default 1280x720)"},
         quality_option(),
         attenuation_size_option(),
         mipmaps_option(),
         light_volumes_option(),
         {"--seconds", true, false, "quit after this many seconds of wall time"},
         {"--screenshots", true, false,
          "save the first N frames as screenshots, as F12 does (for scripted checks)"},
         confine_option(),
         max_image_pixels_option()}};
    return spec;
}

// What the keys change, read by the loop.
struct Controls {
    RenderToggles toggles;
    FlyCamera fly;
    double time_scale = 1.0;
    // Flying speed in scene radii per second: half a radius, times the wheel's steps.
    double speed_radii = 0.5;
    bool paused = false, show_help = false, want_screenshot = false, want_reload = false;
    bool show_status = true;
    bool want_camera_printed = false;
    double mouse_x = 0.0, mouse_y = 0.0; // the cursor at the last frame
};

void on_key(GLFWwindow* window, int key, int, int action, int) {
    if (action != GLFW_PRESS)
        return;
    auto* c = static_cast<Controls*>(glfwGetWindowUserPointer(window));
    RenderToggles& t = c->toggles;
    switch (key) {
    case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window, GLFW_TRUE);
        break;
    case GLFW_KEY_P:
        c->paused = !c->paused;
        break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
        c->time_scale = std::min(c->time_scale * 2.0, 64.0);
        break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
        c->time_scale = std::max(c->time_scale / 2.0, 1.0 / 64.0);
        break;
    case GLFW_KEY_1:
        t.specular = !t.specular;
        break;
    case GLFW_KEY_2:
        t.parallax = !t.parallax;
        break;
    case GLFW_KEY_3:
        t.attenuation = !t.attenuation;
        break;
    case GLFW_KEY_4:
        t.emissive = !t.emissive;
        break;
    case GLFW_KEY_5:
        t.normal_maps = !t.normal_maps;
        break;
    case GLFW_KEY_6:
        t.shadows = !t.shadows;
        break;
    case GLFW_KEY_L:
        t.light_markers = !t.light_markers;
        break;
    case GLFW_KEY_K:
        t.light_scissors = !t.light_scissors;
        break;
    case GLFW_KEY_N:
        t.surface_view = t.surface_view == SurfaceView::Lit        ? SurfaceView::Normals
                         : t.surface_view == SurfaceView::Normals  ? SurfaceView::Tangents
                         : t.surface_view == SurfaceView::Tangents ? SurfaceView::Bitangents
                                                                   : SurfaceView::Lit;
        break;
    case GLFW_KEY_O:
        c->show_status = !c->show_status;
        break;
    case GLFW_KEY_H:
        c->show_help = !c->show_help;
        break;
    case GLFW_KEY_C:
        c->fly.active = false;
        break;
    case GLFW_KEY_V:
        c->want_camera_printed = true;
        break;
    case GLFW_KEY_F12:
        c->want_screenshot = true;
        break;
    case GLFW_KEY_R:
        c->want_reload = true;
        break;
    default:
        break;
    }
}

// Each wheel notch multiplies the speed by this (or divides by it).
constexpr double speed_step = 1.25;

void on_scroll(GLFWwindow* window, double, double notches) {
    auto* c = static_cast<Controls*>(glfwGetWindowUserPointer(window));
    c->speed_radii = std::clamp(c->speed_radii * std::pow(speed_step, notches), 1e-4, 1e4);
}

// The scene camera, or the fly camera once a move or a drag took over from it.
CameraState steer(GLFWwindow* w, Controls& c, CameraState camera, double scene_radius, double dt) {
    double mx = 0.0, my = 0.0;
    glfwGetCursorPos(w, &mx, &my);
    auto down = [&](int key) { return glfwGetKey(w, key) == GLFW_PRESS; };
    const bool left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool alt = down(GLFW_KEY_LEFT_ALT) || down(GLFW_KEY_RIGHT_ALT);
    // Alt + left for a touchpad without a right button.
    const bool orbiting =
        glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS || (left && alt);
    const bool dragging = left || orbiting;
    glm::dvec3 move(double(down(GLFW_KEY_D)) - double(down(GLFW_KEY_A)),
                    double(down(GLFW_KEY_E)) - double(down(GLFW_KEY_Q)),
                    double(down(GLFW_KEY_W)) - double(down(GLFW_KEY_S)));
    FlyCamera& fly = c.fly;
    if ((dragging && (mx != c.mouse_x || my != c.mouse_y)) || move != glm::dvec3(0.0)) {
        if (!fly.active)
            fly.take_over(camera);
        if (dragging) {
            const glm::dvec3 pivot = fly.position + fly.forward() * fly.orbit_distance;
            // Orbiting turns the view against the drag, so the scene follows the cursor.
            const double turn = orbiting ? -1.0 : 1.0;
            fly.yaw += turn * (mx - c.mouse_x) * 0.005;
            fly.pitch = std::clamp(fly.pitch - turn * (my - c.mouse_y) * 0.005, -1.55, 1.55);
            if (orbiting)
                fly.position = pivot - fly.forward() * fly.orbit_distance;
        }
        const bool fast = down(GLFW_KEY_LEFT_SHIFT) || down(GLFW_KEY_RIGHT_SHIFT);
        const double speed = c.speed_radii * scene_radius * (fast ? 4.0 : 1.0);
        glm::dvec3 f = fly.forward();
        glm::dvec3 right = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0)));
        fly.position += (f * move.z + right * move.x + glm::dvec3(0, 1, 0) * move.y) * speed * dt;
    }
    c.mouse_x = mx;
    c.mouse_y = my;
    if (fly.active) {
        camera.position = fly.position;
        // The orbit pivot, so a printed camera keeps the point it turns about.
        camera.target = fly.position + fly.forward() * fly.orbit_distance;
        camera.up = {0, 1, 0};
    }
    return camera;
}

// What the last frame cost, averaged over the title's half second.
struct FrameTiming {
    double ms = 0.0;
    FrameStats stats;
};

// The last failed load's errors (red), the status and the keys when asked for.
void draw_overlay(const Player& player, const Controls& c, const FrameTiming& timing,
                  double scene_time, int width, int height) {
    float y = 12.0f;
    if (!player.error.empty())
        y += draw_text_at(player.error, 12.0f, y, width, height, glm::vec3(1.0f, 0.35f, 0.3f));
    std::vector<std::string> lines;
    if (c.show_status && player.renderer) {
        report::PlayerStatus status;
        status.frame_ms = timing.ms;
        status.fps = timing.ms > 0.0 ? 1000.0 / timing.ms : 0.0;
        status.passes = timing.stats.passes;
        status.draws = timing.stats.draws;
        status.quality = player.renderer->settings().quality;
        status.toggles = c.toggles;
        status.paused = c.paused;
        status.time_scale = c.time_scale;
        status.scene_time = scene_time;
        status.speed = c.speed_radii * player.scene_radius;
        lines = report::status_lines(status);
    }
    if (c.show_help) {
        lines.push_back("");
        std::string help = keys_help;
        for (std::size_t start = 0; start < help.size();) {
            std::size_t end = help.find('\n', start);
            lines.push_back(help.substr(start, end - start));
            start = end == std::string::npos ? help.size() : end + 1;
        }
    }
    draw_text_at(lines, 12.0f, y, width, height);
}

void show_title(GLFWwindow* w, const Player& player, const Controls& c, const FrameTiming& timing,
                double scene_time) {
    char title[512];
    if (!player.renderer) {
        std::snprintf(title, sizeof title, "Lanterne - %s - NOT LOADED, see overlay",
                      player.scene_path.c_str());
        glfwSetWindowTitle(w, title);
        return;
    }
    std::snprintf(title, sizeof title,
                  "Lanterne - %s - %s - %.0f fps, %.1f ms, %d passes, %d draws - t=%.1fs x%g%s - "
                  "speed %.3g/s%s",
                  player.scene_path.c_str(), quality_name(player.renderer->settings().quality),
                  1000.0 / timing.ms, timing.ms, timing.stats.passes, timing.stats.draws,
                  scene_time, c.time_scale, c.paused ? " (paused)" : "",
                  c.speed_radii * player.scene_radius,
                  player.error.empty() ? "" : " - RELOAD FAILED, see overlay");
    glfwSetWindowTitle(w, title);
}

// Bad input is reported before any window opens.
int check_input(const Args& args, Player& player, int* width, int* height, double* quit_after,
                int* screenshots) {
    if (!size_from_args(args, "play", width, height))
        return exit_bad_input;
    if (args.has("--seconds") && !parse_double(args.value("--seconds", ""), quit_after)) {
        std::fprintf(stderr, "lanterne play: --seconds takes a number\n");
        return exit_bad_input;
    }
    if (!whole_option(args, "--screenshots", 0, 1e6, screenshots)) {
        std::fprintf(stderr, "lanterne play: --screenshots takes a whole number from 0\n");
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
        std::fprintf(stderr, "lanterne play: %s: %s\n", player.scene_path.c_str(), outside.c_str());
        return exit_bad_input;
    }
    std::error_code ec;
    if (!fs::exists(player.scene_path, ec)) {
        std::fprintf(stderr, "lanterne play: %s: no such file\n", player.scene_path.c_str());
        return exit_bad_input;
    }
    // The options alone, whatever the scene says.
    RenderSettings settings;
    std::string error;
    if (!settings_from_args(args, Scene{}, &settings, &error)) {
        std::fprintf(stderr, "lanterne play: %s\n", error.c_str());
        return exit_bad_input;
    }
    return exit_ok;
}

int open_player_window(Window& window, int width, int height) {
    std::string error;
    if (!window.open(width, height, "Lanterne", true, &error)) {
        std::fprintf(stderr, "lanterne play: %s\n", error.c_str());
        return exit_failure;
    }
    if (std::vector<std::string> missing = missing_gl_capabilities(); !missing.empty()) {
        std::fprintf(stderr, "lanterne play: the OpenGL driver lacks what the pipeline needs:\n");
        for (const std::string& name : missing)
            std::fprintf(stderr, "  %s\n", name.c_str());
        return exit_missing_gl;
    }
    return exit_ok;
}

// Until Esc, the window closes, a signal, or `quit_after` seconds (0: never).
// The first `screenshots` frames are saved as F12 saves them.
void play_loop(GLFWwindow* w, Player& player, double quit_after, int screenshots) {
    glfwSwapInterval(1);
    Controls c;
    glfwGetCursorPos(w, &c.mouse_x, &c.mouse_y);
    glfwSetWindowUserPointer(w, &c);
    glfwSetKeyCallback(w, on_key);
    glfwSetScrollCallback(w, on_scroll);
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
                steer(w, c, camera_at(player.scene->camera, scene_time), player.scene_radius, dt);
            if (player.scene->default_light) {
                // The default light is a headlight: it goes where the user flies too.
                Light& headlight = player.scene->lights.front();
                headlight.motion = {};
                headlight.position = camera.position;
            }
            if (c.want_camera_printed) {
                std::printf("%s\n", camera_json(camera).c_str());
                std::fflush(stdout);
                c.want_camera_printed = false;
            }
            stats = player.renderer->render({camera, fb_width, fb_height, scene_time}, c.toggles);
        } else {
            // Nothing loaded yet: the errors on black, until the files are fixed.
            glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        }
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
    int status = exit_ok;
    std::optional<Args> args = parse_args(play_spec(), argv, &status);
    if (!args)
        return status;
    int width = 1280, height = 720;
    double quit_after = 0.0;
    int screenshots = 0;
    Player player;
    if ((status = check_input(*args, player, &width, &height, &quit_after, &screenshots)) !=
        exit_ok)
        return status;
    Window window;
    if ((status = open_player_window(window, width, height)) != exit_ok)
        return status;
    player.reload(); // a broken scene shows its errors and waits for the fix
    std::fprintf(stderr, "%s\n", keys_help);
    play_loop(window.handle(), player, quit_after, screenshots);
    return exit_ok;
}

} // namespace lanterne::app
