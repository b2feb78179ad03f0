// --background: the scene's "background" from the command line.
#include "options.h"
#include "say.h"

#include "scene/color.h"

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace lanterne::app {

const OptionSpec& background_option() {
    static const OptionSpec option{
        "--background", true, false,
        "R,G,B or #rrggbb: the color of pixels no object covers, over the scene's\n"
        "                          \"background\"; R,G,B linear as the scene's colors, #rrggbb\n"
        "                          sRGB-encoded as web colors are (default: the scene's,\n"
        "                          black, or grey for a scene without \"camera\")"};
    return option;
}

namespace {

bool hex_digit(char c, int* value) {
    if (c >= '0' && c <= '9')
        *value = c - '0';
    else if (c >= 'a' && c <= 'f')
        *value = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F')
        *value = c - 'A' + 10;
    else
        return false;
    return true;
}

} // namespace

bool parse_background(const std::string& text, glm::vec3* color) {
    if (text.size() == 7 && text[0] == '#') {
        for (int c = 0; c < 3; ++c) {
            int high = 0, low = 0;
            if (!hex_digit(text[std::size_t(1 + 2 * c)], &high) ||
                !hex_digit(text[std::size_t(2 + 2 * c)], &low))
                return false;
            (*color)[c] = float(srgb_to_linear((high * 16 + low) / 255.0));
        }
        return true;
    }
    std::stringstream in(text);
    std::string part;
    int c = 0;
    while (std::getline(in, part, ',')) {
        double value = 0.0;
        if (c == 3 || !parse_double(part, &value) || !(value >= 0.0) || !(value <= FLT_MAX))
            return false;
        (*color)[c++] = float(value);
    }
    return c == 3 && text.back() != ',';
}

bool background_from_args(const Args& args, const char* command, LoadOptions* options) {
    if (!args.has("--background"))
        return true;
    glm::vec3 color(0.0f);
    const std::string text = args.value("--background", "");
    if (parse_background(text, &color)) {
        options->background = color;
        return true;
    }
    say(stderr,
        "lanterne %s: --background: expected R,G,B (three linear values >= 0, as 0.2,0.2,0.2) "
        "or #rrggbb, got \"%s\"\n",
        command, text.c_str());
    return false;
}

} // namespace lanterne::app
