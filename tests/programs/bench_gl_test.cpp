// `lanterne bench`'s Pareto marks (issue 22), run on small scenes: the table's last
// column, the JSON's "pareto" and "dominated_by" and the chart's filled points agree
// with each other and with the rows' own figures. Consistency only: the times are
// the machine's, so no test here says which row is fastest.
#include "support/cli.h"

#include <nlohmann/json.hpp>

#include <sstream>
#include <vector>

namespace lanterne::cli_test {
namespace {

// The table's lines: from the header (the line starting with `first_column`) to the
// first empty line, the header first.
std::vector<std::string> table_lines(const std::string& output, const std::string& first_column) {
    std::vector<std::string> lines;
    std::istringstream in(output);
    for (std::string line; std::getline(in, line);) {
        if (lines.empty() && line.rfind(first_column, 0) != 0)
            continue;
        if (line.empty())
            break;
        lines.push_back(line);
    }
    return lines;
}

// `b` dominates `a`: no slower, no farther from the reference, one of them strictly.
bool dominates(const nlohmann::json& b, const nlohmann::json& a) {
    const double tb = b["wall_ms"], ta = a["wall_ms"], pb = b["psnr"], pa = a["psnr"];
    return tb <= ta && pb >= pa && (tb < ta || pb > pa);
}

// Every row's marks against the figures of the rows, and the table's column against
// the marks; the labels of the rows a row with mipmaps is dominated by, without them.
void expect_consistent_marks(const nlohmann::json& rows, const std::vector<std::string>& table) {
    ASSERT_EQ(table.size(), rows.size() + 1) << "a header and a line a row";
    EXPECT_EQ(table[0].substr(table[0].size() - 6), "pareto") << table[0];
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const nlohmann::json& row = rows[i];
        const std::string label = row["label"], line = table[i + 1];
        SCOPED_TRACE(label);
        ASSERT_TRUE(row.contains("pareto") && row.contains("dominated_by")) << row;
        if (row["valid"] != true) {
            EXPECT_TRUE(row["pareto"].is_null());
            continue;
        }
        if (row["pareto"] == "front") {
            EXPECT_TRUE(row["dominated_by"].is_null());
            EXPECT_EQ(line.substr(line.size() - 7), "  front") << line;
            for (const nlohmann::json& other : rows) {
                if (other["valid"] == true) {
                    EXPECT_FALSE(dominates(other, row)) << "by " << other["label"];
                }
            }
            continue;
        }
        ASSERT_EQ(row["pareto"], "dominated") << row;
        const std::string by = row["dominated_by"];
        EXPECT_NE(line.find("  dominated by " + by + " ("), std::string::npos) << line;
        bool found = false;
        for (const nlohmann::json& other : rows)
            if (other["label"] == by) {
                found = true;
                EXPECT_EQ(other["valid"], true);
                EXPECT_TRUE(dominates(other, row)) << other << "\n" << row;
                EXPECT_NEAR(row["dominated_by_time_ratio"].get<double>(),
                            other["wall_ms"].get<double>() / row["wall_ms"].get<double>(), 1e-9);
                EXPECT_NEAR(row["dominated_by_psnr_gain_db"].get<double>(),
                            other["psnr"].get<double>() - row["psnr"].get<double>(), 1e-9);
                // The named dominator is the fastest of those that dominate.
                for (const nlohmann::json& third : rows) {
                    if (third["valid"] == true && dominates(third, row)) {
                        EXPECT_GE(third["wall_ms"].get<double>(), other["wall_ms"].get<double>())
                            << third["label"];
                    }
                }
            }
        EXPECT_TRUE(found) << "no row named " << by;
    }
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        ++n;
    return n;
}

// The note lines ("\n  A: by B\n") bench prints for each row dominated by a row
// without `with`, where the row itself has it.
template <class With>
std::vector<std::string> dominated_by_rows_without(const nlohmann::json& rows, With with) {
    std::vector<std::string> lines;
    for (const nlohmann::json& row : rows)
        if (row["pareto"] == "dominated" && with(row))
            for (const nlohmann::json& other : rows)
                if (other["label"] == row["dominated_by"] && !with(other))
                    lines.push_back("\n  " + row["label"].get<std::string>() + ": by " +
                                    other["label"].get<std::string>() + "\n");
    return lines;
}

std::size_t front_rows(const nlohmann::json& rows) {
    std::size_t n = 0;
    for (const nlohmann::json& row : rows)
        n += row["pareto"] == "front";
    return n;
}

TEST_F(Scratch, BenchMarksTheParetoFrontOfTheTiersInTableJsonAndChart) {
    const std::string json = (dir_ / "bench.json").string(), chart = (dir_ / "bench.svg").string();
    Result r = run("bench " + source("configs/tutorial.json") +
                   " --size 64x48 --frames 3 --warmup 0 --error-frames 1 --json " + json +
                   " --chart " + chart);
    ASSERT_EQ(r.status, 0) << r.output;
    const nlohmann::json report = nlohmann::json::parse(std::ifstream(json));
    const nlohmann::json& rows = report["rows"];
    ASSERT_GE(rows.size(), 6u);
    expect_consistent_marks(rows, table_lines(r.output, "tier      attenuation"));
    // Some row is on the front: the fastest of them can be dominated by none.
    EXPECT_GE(front_rows(rows), 1u);
    EXPECT_CONTAINS(r.output, "\npareto: a row is dominated when another is no slower");
    // Tier rows are all compared without mipmaps: no note on them. A multisampled row
    // dominated by one without gets its own note, naming the pair.
    EXPECT_EQ(r.output.find("rows with mipmaps by a row without"), std::string::npos);
    const std::vector<std::string> aa_pairs = dominated_by_rows_without(
        rows, [](const nlohmann::json& row) { return row["antialias"] > 1; });
    EXPECT_EQ(r.output.find("multisampled rows by a row without") != std::string::npos,
              !aa_pairs.empty())
        << r.output;
    for (const std::string& pair : aa_pairs)
        EXPECT_CONTAINS(r.output, pair);
    std::ifstream in(chart);
    const std::string svg((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(count(svg, "<circle class=\"front\""), front_rows(rows)) << svg;
    EXPECT_EQ(count(svg, "<circle class=\"dominated\""), rows.size() - front_rows(rows)) << svg;
    EXPECT_CONTAINS(svg, "hollow: dominated");
}

// --modes: the same marks; and where a row with mipmaps is dominated by one without,
// the note that the reference cannot tell what mipmaps are for, naming the pair.
TEST_F(Scratch, BenchModesMarksTheParetoFrontAndSaysWhenMipmapsLoseOnErrorAlone) {
    const std::string json = (dir_ / "bench.json").string();
    Result r = run("bench " + source("configs/quad.json") +
                   " --modes --size 64x48 --frames 3 --warmup 0 --error-frames 1 --json " + json);
    ASSERT_EQ(r.status, 0) << r.output;
    const nlohmann::json report = nlohmann::json::parse(std::ifstream(json));
    const nlohmann::json& rows = report["rows"];
    ASSERT_EQ(rows.size(), 5u);
    expect_consistent_marks(rows, table_lines(r.output, "mode     mipmaps"));
    const std::vector<std::string> pairs = dominated_by_rows_without(
        rows, [](const nlohmann::json& row) { return row["mipmaps"] != "off"; });
    const bool note =
        r.output.find("Dominated by the error figure only, rows with mipmaps") != std::string::npos;
    EXPECT_EQ(note, !pairs.empty()) << r.output;
    for (const std::string& pair : pairs)
        EXPECT_CONTAINS(r.output, pair);
}

// No frames compared: no row takes part, the column says "-" and the JSON null.
TEST_F(Scratch, BenchWithoutComparedFramesMarksNoRow) {
    const std::string json = (dir_ / "bench.json").string();
    Result r = run("bench " + source("configs/gold.json") +
                   " --size 32x24 --frames 1 --warmup 0 --error-frames 0 --json " + json);
    ASSERT_EQ(r.status, 0) << r.output;
    const nlohmann::json report = nlohmann::json::parse(std::ifstream(json));
    for (const nlohmann::json& row : report["rows"]) {
        EXPECT_TRUE(row["pareto"].is_null()) << row;
        EXPECT_TRUE(row["dominated_by"].is_null()) << row;
    }
    const std::vector<std::string> table = table_lines(r.output, "tier      attenuation");
    ASSERT_EQ(table.size(), report["rows"].size() + 1);
    for (std::size_t i = 1; i < table.size(); ++i)
        EXPECT_EQ(table[i].substr(table[i].size() - 3), "  -") << table[i];
    EXPECT_EQ(r.output.find("\npareto: "), std::string::npos);
}

} // namespace
} // namespace lanterne::cli_test
