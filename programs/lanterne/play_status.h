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

// The last failed load's errors (red), the status and the keys when asked for.
void draw_overlay(const Player& player, const Controls& c, const FrameTiming& timing,
                  double scene_time, int width, int height);
void show_title(GLFWwindow* w, const Player& player, const Controls& c, const FrameTiming& timing,
                double scene_time);

} // namespace lanterne::app
