// lanterne capture: what the capture's files share, the run checked before any
// context opens (capture_setup.cpp) and the frames rendered (capture.cpp).
#pragma once

#include "prologue.h"

#include "io/io.h"
#include "report/report.h"

#include <cstddef>
#include <filesystem>
#include <string>

namespace lanterne::app {

const CommandSpec& capture_spec();

// Everything a capture needs, checked before a window opens.
struct Capture : Prologue {
    Capture() : Prologue("capture") {}
    // load_options are the scene's and the script's.
    CaptureScript script;
    bool with_reference = false;
    bool keep_reference = false; // --keep-reference: NAME_reference.png beside the heat map
    std::filesystem::path out_dir;
    bool comparisons_valid = true;
    // The frames of the whole list, and the index in it of script.frames[0].
    std::size_t frames_total = 0, first_index = 0;
    // Lights listed in full in each frame's report entry (--report-lights).
    std::size_t report_lights = report::kReportLightsDefault;
    std::string expect_dir;
    report::DiffLimits limits;
};

// "lanterne capture: MESSAGE" on stderr.
void capture_error(const std::string& message);
// Everything from the arguments and the scene, before a context opens.
int prepare(Capture& c);
// The output folder, and the report checked writable before any frame is rendered.
int prepare_outputs(Capture& c);

} // namespace lanterne::app
