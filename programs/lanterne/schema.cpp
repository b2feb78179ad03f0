// lanterne schema: the JSON Schemas of scene files and capture scripts.
#include "args.h"
#include "commands.h"
#include "say.h"

#include "base/diagnostics.h"
#include "io/schema.h"

#include <cstdio>

namespace lanterne::app {

int run_schema(const std::vector<std::string>& argv) {
    const CommandSpec spec{"schema",
                           "scene|capture",
                           "Print the JSON Schema (draft 2020-12) of scene files or of capture\n"
                           "scripts, the one committed as configs/schema/scene.schema.json and\n"
                           "configs/schema/capture.schema.json.",
                           1,
                           1,
                           {}};
    int status = exit_bad_input;
    std::optional<Args> args = parse_args(spec, argv, &status);
    if (!args)
        return status;
    const std::string& kind = args->positional[0];
    if (kind == "scene" || kind == "capture") {
        say_text(stdout, (kind == "scene" ? scene_schema_text() : capture_schema_text()).c_str());
        return exit_ok;
    }
    std::string guess = closest_match(kind, {"scene", "capture"});
    say(stderr, "lanterne schema: unknown schema \"%s\"%s (scene, capture)\n", kind.c_str(),
        guess.empty() ? "" : ("; did you mean \"" + guess + "\"?").c_str());
    return exit_bad_input;
}

} // namespace lanterne::app
