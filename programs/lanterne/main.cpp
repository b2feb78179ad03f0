#include "args.h"
#include "commands.h"
#include "say.h"
#include "version.h"

#include "base/diagnostics.h"

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

const char* overview = R"(usage: lanterne COMMAND [ARGS]

commands:
  play [SCENE]       play a scene in a window (default: the tutorial scene)
  capture SCENE      render frames off-screen to PNG, with a JSON report
  check SCENE        validate a scene and its assets without opening a window
  bench [SCENE]      print ms per frame (default: the tutorial scene at 1280x720)
  reference SCENE    render the exact answer on the CPU, in double precision
  compare EXPECTED ACTUAL
                     compare two PNGs or two capture folders within limits
  merge-reports REPORT.json... --out FILE
                     join the reports of a capture spread over runs (--frames A-B)
  schema scene|capture
                     print the JSON Schema of scene files or capture scripts

`lanterne COMMAND --help` describes each; `lanterne --version` prints the
version (the commit it was built from). Exit status: 0 ok, 1 failure,
2 bad input, 3 missing OpenGL capability.
)";

} // namespace

int main(int argc, char** argv) {
    using namespace lanterne::app;
    if (argc < 2) {
        say_text(stderr, overview);
        return exit_bad_input;
    }
    // Status lines reach a piped log as they are printed, not when a buffer fills.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    std::string command = argv[1];
    std::vector<std::string> rest(argv + 2, argv + argc);
    try {
        if (command == "play")
            return run_play(rest);
        if (command == "capture")
            return run_capture(rest);
        if (command == "check")
            return run_check(rest);
        if (command == "bench")
            return run_bench(rest);
        if (command == "reference")
            return run_reference(rest);
        if (command == "compare")
            return run_compare(rest);
        if (command == "merge-reports")
            return run_merge_reports(rest);
        if (command == "schema")
            return run_schema(rest);
        if (command == "--version") {
            say(stdout, "lanterne %s\n", version());
            return exit_ok;
        }
        if (command == "--help" || command == "-h" || command == "help") {
            say_text(stdout, overview);
            return exit_ok;
        }
    } catch (const std::exception& e) {
        say(stderr, "lanterne %s: internal error: %s\n", command.c_str(), e.what());
        return exit_failure;
    }
    std::string guess =
        lanterne::closest_match(command, {"play", "capture", "check", "bench", "reference",
                                          "compare", "merge-reports", "schema"});
    say(stderr, "lanterne: unknown command \"%s\"%s\n\n", command,
        guess.empty() ? "" : "; did you mean \"" + guess + "\"?");
    say_text(stderr, overview);
    return exit_bad_input;
}
