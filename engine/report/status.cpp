#include "report/report.h"

#include <cstdio>

namespace lanterne::report {

std::vector<std::string> status_lines(const PlayerStatus& s) {
    char line[256];
    std::vector<std::string> lines;
    std::snprintf(line, sizeof line, "%.0f fps  %.1f ms  %d passes  %d draws  %s tier", s.fps,
                  s.frame_ms, s.passes, s.draws, quality_name(s.quality));
    lines.push_back(line);
    std::snprintf(line, sizeof line, "t=%.2fs  time x%g%s  speed %.3g/s", s.scene_time,
                  s.time_scale, s.paused ? "  PAUSED" : "", s.speed);
    lines.push_back(line);
    // The parts left out, by their key, and the debug views on: a normal frame
    // shows "all on".
    const RenderToggles& t = s.toggles;
    std::string off;
    auto part = [&](bool on, const char* name) {
        if (!on)
            off += (off.empty() ? "" : ", ") + std::string(name);
    };
    part(t.specular, "1 specular");
    part(t.parallax, "2 parallax");
    part(t.attenuation, "3 attenuation");
    part(t.emissive, "4 emissive");
    part(t.normal_maps, "5 normal maps");
    part(t.shadows, "6 shadows");
    std::string views;
    auto view = [&](bool on, const std::string& name) {
        if (on)
            views += (views.empty() ? "" : ", ") + name;
    };
    view(t.light_markers, "L markers");
    view(t.light_scissors, "K scissors");
    view(t.surface_view != SurfaceView::Lit, std::string("N ") + surface_view_name(t.surface_view));
    lines.push_back(off.empty() ? "all on" : "off: " + off);
    if (!views.empty())
        lines.push_back("debug: " + views);
    return lines;
}

} // namespace lanterne::report
