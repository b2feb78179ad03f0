#include "play_status.h"

#include "base/diagnostics.h"
#include "report/report.h"

#include <GLFW/glfw3.h>

#include <cstdio>
#include <string>
#include <vector>

namespace lanterne::app {

void update_warnings(Player& player, Controls& c, double now) {
    if (c.key_pressed)
        player.warnings_until = 0.0;
    c.key_pressed = false;
    if (player.warnings_new)
        player.warnings_until = now + kWarningsShownSeconds;
    player.warnings_new = false;
    if (now >= player.warnings_until)
        player.warnings_until = 0.0;
}

void draw_overlay(const Player& player, const Controls& c, const FrameTiming& timing,
                  double scene_time, int width, int height) {
    std::vector<TextBlock> blocks;
    if (!player.error.empty())
        blocks.push_back({player.error, glm::vec3(1.0f, 0.35f, 0.3f)});
    if (player.warnings_until > 0.0 && !player.warnings.empty()) {
        std::vector<std::string> lines = {std::to_string(player.warnings.size()) +
                                          " warning(s) in the last load (any key hides them):"};
        lines.insert(lines.end(), player.warnings.begin(), player.warnings.end());
        blocks.push_back({lines, glm::vec3(1.0f, 0.8f, 0.3f)});
    }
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
    blocks.push_back({lines, glm::vec3(1.0f)});
    draw_text_panel(blocks, width, height);
}

void show_title(GLFWwindow* w, const Player& player, const Controls& c, const FrameTiming& timing,
                double scene_time) {
    char title[512];
    if (!player.renderer) {
        std::snprintf(title, sizeof title, "Lanterne - %s - NOT LOADED, see overlay",
                      printable(player.scene_path).c_str());
        glfwSetWindowTitle(w, title);
        return;
    }
    std::snprintf(title, sizeof title,
                  "Lanterne - %s - %s - %.0f fps, %.1f ms, %d passes, %d draws - t=%.1fs x%g%s - "
                  "speed %.3g/s%s",
                  printable(player.scene_path).c_str(),
                  quality_name(player.renderer->settings().quality), 1000.0 / timing.ms, timing.ms,
                  timing.stats.passes, timing.stats.draws, scene_time, c.time_scale,
                  c.paused ? " (paused)" : "", c.speed_radii * player.scene_radius,
                  player.error.empty() ? "" : " - RELOAD FAILED, see overlay");
    glfwSetWindowTitle(w, title);
}

} // namespace lanterne::app
