// What the player shows of itself: the overlay over the scene (a failed load's
// errors, the status, the keys) and the window's title.
#pragma once

#include "play_input.h"
#include "player.h"

#include "frontend/frontend.h"

struct GLFWwindow;

namespace lanterne::app {

// What the last frame cost, averaged over the title's half second.
struct FrameTiming {
    double ms = 0.0;
    FrameStats stats;
};

// How long a load's new warnings stay on screen unless a key is pressed.
constexpr double kWarningsShownSeconds = 10.0;
// Shows a load's new warnings from `now`, hides them after kWarningsShownSeconds or
// at a key press.
void update_warnings(Player& player, Controls& c, double now);
// The last failed load's errors (red), the last load's warnings while shown (amber),
// the status and the keys when asked for: wrapped to the window, on a backdrop.
void draw_overlay(const Player& player, const Controls& c, const FrameTiming& timing,
                  double scene_time, int width, int height);
void show_title(GLFWwindow* w, const Player& player, const Controls& c, const FrameTiming& timing,
                double scene_time);

} // namespace lanterne::app
