#include "say.h"

#include <cstdarg>
#include <vector>

namespace lanterne::app {

void say_text(std::FILE* to, const std::string& text) {
    std::fputs(printable(text, true).c_str(), to);
}

namespace detail {

// The format's own control characters (its newlines) are kept; the arguments came
// escaped.
void say_formatted(std::FILE* to, const char* format, ...) {
    std::va_list args, again;
    va_start(args, format);
    va_copy(again, args);
    const int size = std::vsnprintf(nullptr, 0, format, args);
    va_end(args);
    if (size > 0) {
        std::vector<char> text(static_cast<std::size_t>(size) + 1);
        std::vsnprintf(text.data(), text.size(), format, again);
        std::fwrite(text.data(), 1, static_cast<std::size_t>(size), to);
    }
    va_end(again);
}

} // namespace detail
} // namespace lanterne::app
