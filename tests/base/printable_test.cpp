// No byte of the input reaches a terminal as a control character: a name holding a
// newline would forge a line of its own, ESC and OSC sequences would clear the screen
// or set the window's title.
#include "base/diagnostics.h"

#include <gtest/gtest.h>

namespace lanterne {
namespace {

TEST(Printable, EscapesControlCharactersAsJsonDoes) {
    EXPECT_EQ(printable("a\nb\rc\td\be\ff"), "a\\nb\\rc\\td\\be\\ff");
    EXPECT_EQ(printable(std::string("nul\0here", 8)), "nul\\u0000here");
    EXPECT_EQ(printable("\x1b[2J\x1b]0;title\x07"), "\\u001b[2J\\u001b]0;title\\u0007");
    EXPECT_EQ(printable("del\x7f"), "del\\u007f");
}

TEST(Printable, EscapesC1ControlsAndBytesThatAreNotUtf8) {
    // U+009B (CSI) written as UTF-8, and a lone 0x9b: both start an escape sequence on
    // terminals that take 8-bit controls.
    EXPECT_EQ(printable("\xc2\x9b"
                        "2J"),
              "\\u009b2J");
    EXPECT_EQ(printable("\x9b"
                        "2J"),
              "\\x9b2J");
    EXPECT_EQ(printable("cut\xe2\x82"), "cut\\xe2\\x82");    // a truncated sequence
    EXPECT_EQ(printable("\xc0\xaf"), "\\xc0\\xaf");          // overlong '/'
    EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80"); // a surrogate
}

TEST(Printable, LeavesPrintableTextAndUtf8Alone) {
    const std::string text = "pierre_normal.png \xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x94\xa6 "
                             "\xc2\xa0nbsp \\n stays";
    EXPECT_EQ(printable(text), text);
}

TEST(Printable, KeepsNewlinesOnlyWhenAsked) {
    EXPECT_EQ(printable("one\ntwo\x1b", true), "one\ntwo\\u001b");
}

TEST(Quoted, IsAJsonStringOfTheName) {
    EXPECT_EQ(quoted("a\"b\\c\nd\x1b"), "\"a\\\"b\\\\c\\nd\\u001b\"");
}

TEST(Diagnostic, EveryFieldIsPrintable) {
    Diagnostics diag;
    diag.error("scene\x1b]0;x\x07.json", "/materials/a\nb",
               "texture \"x\nscene.json: ok\" is missing");
    diag.error(FileLocation{"p.fp", 3, 2}, "syntax error\x1b[2J", {"MOV\x1b[2J r;", " ^"});
    diag.warning("w\n.json", "", "odd");
    const std::string errors = diag.to_string() + diag.warnings_to_string();
    for (char c : errors)
        EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << errors;
    EXPECT_NE(
        errors.find("scene\\u001b]0;x\\u0007.json: /materials/a\\nb: texture \"x\\nscene.json: "
                    "ok\" is missing\n"),
        std::string::npos)
        << errors;
    // The listing's lines are the program's own: they stay lines, their text escaped.
    EXPECT_NE(errors.find("p.fp:3:2: syntax error\\u001b[2J\n    MOV\\u001b[2J r;\n     ^\n"),
              std::string::npos)
        << errors;
    EXPECT_NE(errors.find("warning: w\\n.json: odd\n"), std::string::npos) << errors;
    // Exactly the lines written: no line forged by a name.
    EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n'), 5) << errors;
}

TEST(Diagnostic, FilesOverTheLimitArePrintableToo) {
    Diagnostics diag;
    for (std::size_t i = 0; i <= kMaxErrorsPerFile; ++i)
        diag.error("bad\nname.json", "", "x");
    const std::string errors = diag.to_string();
    EXPECT_NE(errors.find("... and 1 more error in bad\\nname.json\n"), std::string::npos);
}

} // namespace
} // namespace lanterne
