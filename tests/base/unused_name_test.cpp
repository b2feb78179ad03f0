// Screenshots never overwrite one another: a name already taken gets a number.
#include "base/files.h"

#include "support/temp_file.h"

#include <gtest/gtest.h>

namespace lanterne {
namespace {

TEST(UnusedName, TakenNamesGetTheNextNumber) {
    test::TempDir dir;
    const std::string stem = dir.path("screenshot-20240101-120000-123");
    EXPECT_EQ(first_unused_name(stem, ".png"), stem + ".png");
    dir.write("screenshot-20240101-120000-123.png", "first");
    EXPECT_EQ(first_unused_name(stem, ".png"), stem + "-2.png");
    dir.write("screenshot-20240101-120000-123-2.png", "second");
    EXPECT_EQ(first_unused_name(stem, ".png"), stem + "-3.png");
}

} // namespace
} // namespace lanterne
