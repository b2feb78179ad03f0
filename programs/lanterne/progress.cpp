#include "progress.h"

#include <cstdio>
#include <unistd.h>

namespace lanterne::app {

const OptionSpec& quiet_option() {
    static const OptionSpec option{"--quiet", false, false,
                                   "no progress line (it is shown only on a terminal anyway)"};
    return option;
}

namespace {

std::string minutes_seconds(double seconds) {
    const long whole = static_cast<long>(seconds + 0.5);
    char text[32];
    std::snprintf(text, sizeof text, "%ld:%02ld", whole / 60, whole % 60);
    return text;
}

} // namespace

Progress::Progress(const std::string& command, int total, const Args& args)
    : command_(command), total_(total), shown_(!args.has("--quiet") && isatty(fileno(stderr)) == 1),
      start_(std::chrono::steady_clock::now()) {}

void Progress::show(int done) {
    if (!shown_)
        return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::string line = command_ + ": frame " + std::to_string(done) + " of " +
                       std::to_string(total_) + ", " + minutes_seconds(elapsed) + " elapsed";
    if (done > 0 && done < total_)
        line += ", about " + minutes_seconds(elapsed / done * (total_ - done)) + " left";
    // Status lines go to stdout, the progress line to stderr: on one terminal
    // stdout is flushed first so that the line drawn over is the progress line.
    std::fflush(stdout);
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    std::fflush(stderr);
    drawn_ = true;
}

void Progress::clear() {
    if (!drawn_)
        return;
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    drawn_ = false;
}

} // namespace lanterne::app
