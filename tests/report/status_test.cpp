// The player's on-screen status block: what the title bar shows, and the toggles.
#include "frontend/frontend.h"
#include "report/report.h"

#include <gtest/gtest.h>

namespace lanterne {
namespace {

std::string joined(const std::vector<std::string>& lines) {
    std::string all;
    for (const std::string& l : lines)
        all += l + "\n";
    return all;
}

TEST(Status, ShowsTheFrameTierTimeAndToggles) {
    report::PlayerStatus s;
    s.fps = 59.6;
    s.frame_ms = 16.78;
    s.passes = 4;
    s.draws = 17;
    s.quality = Quality::Precise;
    s.paused = true;
    s.time_scale = 0.25;
    s.toggles.parallax = false;
    s.toggles.normal_maps = false;
    s.toggles.shadows = false;
    s.toggles.light_scissors = true;
    s.toggles.surface_view = SurfaceView::Tangents;
    const std::string text = joined(report::status_lines(s));
    for (const char* part :
         {"60 fps", "16.8 ms", "4 passes", "17 draws", "precise tier", "PAUSED", "time x0.25",
          "off: 2 parallax, 5 normal maps, 6 shadows", "debug: K scissors, N tangents"})
        EXPECT_NE(text.find(part), std::string::npos) << part << " in:\n" << text;
}

TEST(Status, ANormalFrameSaysAllOn) {
    const std::string text = joined(report::status_lines(report::PlayerStatus{}));
    EXPECT_NE(text.find("all on"), std::string::npos) << text;
    EXPECT_EQ(text.find("PAUSED"), std::string::npos) << text;
    EXPECT_EQ(text.find("debug:"), std::string::npos) << text;
}

} // namespace
} // namespace lanterne
