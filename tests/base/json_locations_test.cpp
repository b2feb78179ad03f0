// The location table of a JSON text (issue 21): every value's line and column by its
// JSON pointer, numbers out of range replaced by stand-ins, linear work.
#include "base/diagnostics.h"
#include "base/json_locations.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <string>

namespace lanterne {
namespace {

TextPlace at(const JsonLocations& table, const std::string& pointer, bool key = false) {
    TextPlace place;
    if (!table.find(pointer, key, place))
        return {-1, -1};
    return place;
}

#define EXPECT_PLACE(table, pointer, LINE, COLUMN, ...)                                            \
    do {                                                                                           \
        const TextPlace p = at(table, pointer, ##__VA_ARGS__);                                     \
        EXPECT_EQ(p.line, LINE) << pointer;                                                        \
        EXPECT_EQ(p.column, COLUMN) << pointer;                                                    \
    } while (0)

TEST(JsonLocations, ValuesAndKeysByPointerInCharactersAsEditorsCount) {
    std::string text = "{\n"
                       "  // a comment with \"quotes\" and { brackets\n"
                       "  \"lights\": [\n"
                       "    {\"name\": \"é\", \"radius\": 2},\n" // é: 2 bytes, 1 column
                       "\t{\"radius\": /* note */ -2}\n"         // a tab: 1 column
                       "  ],\n"
                       "  \"a/b\": {\"~x\": [[1, 2], [3, true]]},\n"
                       "  \"\\u0041\": null\n" // the key "A", escaped
                       "}";
    const std::string original = text;
    const JsonLocations table = JsonLocations::scan(text);
    EXPECT_EQ(text, original); // nothing out of range: the text is unchanged
    EXPECT_PLACE(table, "", 1, 1);
    EXPECT_PLACE(table, "/lights", 3, 13);
    EXPECT_PLACE(table, "/lights", 3, 3, true);
    EXPECT_PLACE(table, "/lights/0", 4, 5);
    EXPECT_PLACE(table, "/lights/0/name", 4, 14);
    EXPECT_PLACE(table, "/lights/0/radius", 4, 29); // after "é": columns, not bytes
    EXPECT_PLACE(table, "/lights/0/radius", 4, 19, true);
    EXPECT_PLACE(table, "/lights/1/radius", 5, 24);
    EXPECT_PLACE(table, "/a~1b/~0x/1/1", 7, 30);
    EXPECT_PLACE(table, "/A", 8, 13);
    EXPECT_PLACE(table, "/A", 8, 3, true);
    // A key not given is placed at the object it would be in; one under no value of the
    // file (the whole document only) is not placed.
    EXPECT_PLACE(table, "/lights/1/color", 5, 2);
    EXPECT_PLACE(table, "/lights/7", 3, 13);
    EXPECT_PLACE(table, "/camera", -1, -1);
    EXPECT_PLACE(table, "not a pointer", -1, -1);
    // An array element's "key" is its value.
    EXPECT_PLACE(table, "/lights/1", 5, 2, true);
}

TEST(JsonLocations, ARepeatedKeyIsPlacedAtItsLastOccurrenceWhoseValueIsKept) {
    std::string text = "{\"a\": 1,\n \"a\": 2}";
    const JsonLocations table = JsonLocations::scan(text);
    EXPECT_PLACE(table, "/a", 2, 7);
    EXPECT_PLACE(table, "/a", 2, 2, true);
}

TEST(JsonLocations, ALongKeyIsEnteredByThePointerTokenMessagesUse) {
    const std::string key(200, 'k');
    std::string text = "{\"" + key + "\": {\"x\": 1}}";
    const JsonLocations table = JsonLocations::scan(text);
    EXPECT_PLACE(table, "/" + json_pointer_token(key) + "/x", 1, 212);
}

TEST(JsonLocations, NumbersOutOfRangeAreReplacedInPlaceAndListed) {
    const std::string huge(400, '9');
    std::string text = "{\"r\": 1e400,\n \"s\": [-1e400, 1e-400, 1.7e308], \"h\": " + huge + "}";
    const std::size_t size = text.size();
    const JsonLocations table = JsonLocations::scan(text);
    EXPECT_EQ(text.size(), size); // every position the parser reports is the file's
    const auto parsed = nlohmann::json::parse(text);
    EXPECT_EQ(parsed["r"].get<double>(), 1e308);
    EXPECT_EQ(parsed["s"][0].get<double>(), -1e308);
    EXPECT_EQ(parsed["s"][1].get<double>(), 0.0); // an underflow is 0, as the parser reads it
    EXPECT_EQ(parsed["s"][2].get<double>(), 1.7e308);
    EXPECT_EQ(parsed["h"].get<double>(), 1e308);
    ASSERT_EQ(table.out_of_range().size(), 3u);
    EXPECT_EQ(table.out_of_range()[0].pointer, "/r");
    EXPECT_EQ(table.out_of_range()[0].token, "1e400");
    EXPECT_EQ(table.out_of_range()[0].place.line, 1);
    EXPECT_EQ(table.out_of_range()[0].place.column, 7);
    EXPECT_EQ(table.out_of_range()[1].pointer, "/s/0");
    EXPECT_EQ(table.out_of_range()[1].token, "-1e400");
    EXPECT_EQ(table.out_of_range()[1].place.line, 2);
    EXPECT_EQ(table.out_of_range()[1].place.column, 8);
    EXPECT_EQ(table.out_of_range()[2].pointer, "/h");
    EXPECT_EQ(table.out_of_range()[2].token, excerpt(huge));
    EXPECT_TRUE(table.stand_in("/r"));
    EXPECT_TRUE(table.stand_in("/s/0"));
    EXPECT_FALSE(table.stand_in("/s/1"));
    EXPECT_FALSE(table.stand_in("/s")); // only the value itself
}

TEST(JsonLocations, DiagnosticsPlaceEveryMessageAtAPointerOfALocatedFile) {
    std::string text = "{\"lights\": [{\"radius\": -2, \"radus\": 1, \"r\": 1e400}]}";
    auto table = std::make_shared<JsonLocations>(JsonLocations::scan(text));
    Diagnostics diag;
    diag.error("s.json", "/lights/0/radius", "must be a positive number, got -2");
    diag.locate("s.json", table);
    diag.error("s.json", "/lights/0/radius", "must be a positive number, got -2");
    diag.key_error("s.json", "/lights/0/radus", "unknown key \"radus\"");
    diag.warning("s.json", "/lights/0", "a warning");
    diag.error("other.json", "/lights/0/radius", "not this file's");
    diag.error("s.json", "", "about the whole file");
    // About the stand-in of 1e400, reported once by the reader: dropped, not counted.
    diag.error("s.json", "/lights/0/r", "must be at most 1e+38, got 1e+308");
    EXPECT_EQ(diag.size(), 5u);
    EXPECT_EQ(diag.to_string(), "s.json: /lights/0/radius: must be a positive number, got -2\n"
                                "s.json:1:24: /lights/0/radius: must be a positive number, got -2\n"
                                "s.json:1:28: /lights/0/radus: unknown key \"radus\"\n"
                                "other.json: /lights/0/radius: not this file's\n"
                                "s.json: about the whole file\n");
    EXPECT_EQ(diag.warnings_to_string(), "warning: s.json:1:13: /lights/0: a warning\n");
    EXPECT_EQ(diag.where("s.json", "/lights/0/radus"), "s.json:1:37: /lights/0/radus");
}

// Issue 20 made loading linear; the table must keep it so. Counted work (bytes,
// values, probes), not time: 4x the values cost 4x the work, within 10% (the constant
// parts: the root, the closing bracket), and a lookup costs its pointer, not the file.
TEST(JsonLocations, ScanAndLookupWorkIsLinear) {
    const auto document = [](int n) {
        std::string text = "{\"lights\": [";
        for (int i = 0; i < n; ++i)
            text += std::string(i ? "," : "") + "{\"radius\": " + std::to_string(i % 10) +
                    ", \"color\": [1, 2, 3]}";
        return text + "]}";
    };
    std::string small = document(10000), large = document(40000);
    const JsonLocations a = JsonLocations::scan(small), b = JsonLocations::scan(large);
    EXPECT_EQ(b.values(), 2 + 40000u * 6);
    const double ratio = double(b.work()) / double(a.work());
    EXPECT_GT(ratio, 3.6);
    EXPECT_LT(ratio, 4.4);
    const std::size_t before_a = a.work(), before_b = b.work();
    TextPlace place;
    ASSERT_TRUE(a.find("/lights/9999/color/2", false, place));
    ASSERT_TRUE(b.find("/lights/9999/color/2", false, place));
    EXPECT_EQ(a.work() - before_a, b.work() - before_b);
    EXPECT_LT(b.work() - before_b, 40u);
}

} // namespace
} // namespace lanterne
