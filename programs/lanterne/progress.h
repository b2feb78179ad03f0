// The progress line of the commands that render many frames.
#pragma once

#include "args.h"

#include <chrono>
#include <string>

namespace lanterne::app {

// --quiet, for the commands that show progress.
const OptionSpec& quiet_option();
// "capture: frame 3 of 10, 0:12 elapsed, about 0:28 left", redrawn in place on
// stderr. Shown only on a terminal and without --quiet: a log or a pipe gets the
// commands' status lines alone, which main() line-buffers so that a piped log
// shows each as it is printed.
class Progress {
  public:
    Progress(const std::string& command, int total, const Args& args);
    ~Progress() { clear(); }
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    // `done` of the total are finished; redraws the line.
    void show(int done);
    // Erases the line, so that a status line printed next starts on a clean line.
    void clear();

  private:
    std::string command_;
    int total_ = 0;
    bool shown_ = false, drawn_ = false;
    std::chrono::steady_clock::time_point start_;
};

} // namespace lanterne::app
