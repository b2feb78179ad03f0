// Everything the programs print goes through here, so that no byte of the input
// reaches the terminal as a control character: a name holding "\n" would forge a line
// of its own ("scene.json: ok"), ESC and OSC sequences would clear the screen or
// retitle the window. Every string argument is made printable(), newlines included;
// the newlines of the format are the programs' own lines.
#pragma once

#include "base/diagnostics.h"

#include <cstdio>
#include <string>
#include <type_traits>

namespace lanterne::app {

// `text` printed as is but for its control characters: a text whose lines the
// programs wrote, such as a Diagnostics listing (whose fields are escaped already).
void say_text(std::FILE* to, const std::string& text);

namespace detail {
void say_formatted(std::FILE* to, const char* format, ...);

// A string argument, escaped, alive until the end of the say() call.
struct Printable {
    std::string text;
};
inline Printable escaped(const char* text) {
    return {printable(text ? text : "(null)")};
}
inline Printable escaped(const std::string& text) {
    return {printable(text)};
}
template <class T> T escaped(T value) {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>, "say() takes numbers and strings");
    return value;
}
inline const char* passed(const Printable& p) {
    return p.text.c_str();
}
template <class T> T passed(T value) {
    return value;
}
} // namespace detail

// printf to `to` (stdout or stderr), every string argument (const char* or
// std::string, both as %s) made printable().
template <class... Args> void say(std::FILE* to, const char* format, const Args&... args) {
    detail::say_formatted(to, format, detail::passed(detail::escaped(args))...);
}

} // namespace lanterne::app
