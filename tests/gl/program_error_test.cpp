// Where a rejected ARB program is wrong, without a context (gl/program_error.h): the
// GL tests check the same through Mesa's real answers.
#include "gl/program_error.h"

#include <gtest/gtest.h>

using lanterne::gl::locate_program_error;
using lanterne::gl::ProgramError;

namespace {

const std::string kSource = "!!ARBfp1.0\nTEMP t;\n  FOO result.color, t;\nEND\n";

TEST(ProgramError, TrustsTheLineAndCharOfMesasMessage) {
    ProgramError error;
    error.file = "my.fp";
    error.driver_message = "line 3, char 3: error: syntax error\n";
    locate_program_error(kSource, 12, &error);
    EXPECT_EQ(error.location(), "my.fp:3:3");
    EXPECT_EQ(error.detail(), "line 3, char 3: error: syntax error\n      FOO result.color, t;\n"
                              "      ^");
}

TEST(ProgramError, WithoutALineInTheMessageTakesTheNextTokenAfterThePosition) {
    ProgramError error;
    error.driver_message = "unexpected token";
    locate_program_error(kSource, 18, &error); // the newline after "TEMP t;"
    EXPECT_EQ(error.line, 3);
    EXPECT_EQ(error.column, 3);
    EXPECT_EQ(error.source_line, "  FOO result.color, t;");
}

TEST(ProgramError, AnswersForAnyPositionAndMessage) {
    for (int position : {-5, 0, 1000000}) {
        ProgramError error;
        error.driver_message = "line 2147483647, char 2147483647";
        locate_program_error(kSource, position, &error);
        EXPECT_GE(error.line, 1);
        EXPECT_GE(error.column, 1);
        ProgramError silent;
        locate_program_error("", position, &silent);
        EXPECT_EQ(silent.driver_message, "the driver rejected the program");
        EXPECT_EQ(silent.location(), ":1:1");
    }
}

} // namespace
