// The shape the code keeps so that a reader can hold a piece of it in mind: no function
// under engine/ or programs/ longer than 80 lines, no file under programs/ longer than
// 300 (a command is a thin shell). Data tables and the ARB program generators, which
// read top to bottom, are the exceptions, named below with their reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr int kMaxFunctionLines = 80;
constexpr int kMaxProgramFileLines = 300;

// Functions allowed to be long, each for a reason a reader can check.
bool exempt(const std::string& file, const std::string& signature) {
    // The ARB program generators emit one program each, instruction by instruction, in
    // the order the GPU runs them: cut up, the program would no longer read as one.
    if (file == "engine/shaders/programs.cpp" && signature.find("_program(") != std::string::npos)
        return true;
    return false;
}

struct Function {
    std::string file;
    int line = 0;
    int length = 0;
    std::string signature;
};

std::vector<std::string> lines_of(const fs::path& path) {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    return lines;
}

// Braces outside string and character literals and line comments.
int brace_balance(const std::string& line) {
    int balance = 0;
    char quote = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quote) {
            if (c == '\\')
                ++i;
            else if (c == quote)
                quote = 0;
        } else if (c == '"' || c == '\'') {
            quote = c;
        } else if (c == '/' && i + 1 < line.size() && line[i + 1] == '/') {
            break;
        } else if (c == '{') {
            ++balance;
        } else if (c == '}') {
            --balance;
        }
    }
    return balance;
}

bool ends_with(const std::string& text, const std::string& tail) {
    std::string trimmed = text;
    while (!trimmed.empty() && std::isspace(static_cast<unsigned char>(trimmed.back())))
        trimmed.pop_back();
    return trimmed.size() >= tail.size() &&
           trimmed.compare(trimmed.size() - tail.size(), tail.size(), tail) == 0;
}

// Definitions at namespace scope (clang-format puts them at column 0): a signature of
// up to ten lines ending in "{", then the body to its matching brace. Types and
// initialized tables ("= {", closed by "};") are not functions.
std::vector<Function> functions_of(const fs::path& path, const std::string& name) {
    static const std::regex not_a_function(
        R"(^(#|//|/\*|\*|namespace|\}|struct |class |enum |union |using |extern |static_assert))");
    const std::vector<std::string> lines = lines_of(path);
    std::vector<Function> found;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string& first = lines[i];
        if (first.empty() || std::isspace(static_cast<unsigned char>(first[0])) ||
            std::regex_search(first, not_a_function) || ends_with(first, ";"))
            continue;
        std::size_t open = i;
        while (open < lines.size() && open < i + 10 && !ends_with(lines[open], "{") &&
               !ends_with(lines[open], ";"))
            ++open;
        if (open >= lines.size() || !ends_with(lines[open], "{") || ends_with(lines[open], "= {"))
            continue;
        std::string signature;
        for (std::size_t k = i; k <= open; ++k)
            signature += lines[k] + " ";
        if (signature.find('(') == std::string::npos)
            continue;
        int depth = 0;
        std::size_t close = open;
        for (; close < lines.size(); ++close) {
            depth += brace_balance(lines[close]);
            if (depth <= 0)
                break;
        }
        found.push_back({name, int(i) + 1, int(close - i) + 1, signature});
        i = close;
    }
    return found;
}

std::vector<fs::path> sources_under(const std::string& folder) {
    std::vector<fs::path> files;
    for (const auto& entry :
         fs::recursive_directory_iterator(fs::path(LANTERNE_SOURCE_DIR) / folder)) {
        const std::string ext = entry.path().extension().string();
        if (entry.is_regular_file() && (ext == ".cpp" || ext == ".h"))
            files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::string source_name(const fs::path& path) {
    return fs::relative(path, LANTERNE_SOURCE_DIR).generic_string();
}

TEST(CodeShape, NoFunctionIsLongerThan80Lines) {
    int scanned = 0;
    for (const char* folder : {"engine", "programs"})
        for (const fs::path& path : sources_under(folder))
            for (const Function& f : functions_of(path, source_name(path))) {
                ++scanned;
                if (f.length > kMaxFunctionLines && !exempt(f.file, f.signature))
                    ADD_FAILURE() << f.file << ":" << f.line << ": " << f.length
                                  << " lines (at most " << kMaxFunctionLines
                                  << "): " << f.signature.substr(0, 100);
            }
    EXPECT_GT(scanned, 500); // the scan found the functions
}

TEST(CodeShape, NoFileUnderProgramsIsLongerThan300Lines) {
    for (const fs::path& path : sources_under("programs")) {
        const std::size_t count = lines_of(path).size();
        EXPECT_LE(count, std::size_t(kMaxProgramFileLines))
            << source_name(path) << " has " << count << " lines: split it by purpose";
    }
}

// What the lanterne command prints goes through say() (programs/lanterne/say.h), which
// escapes the control characters of every name it prints: a direct printf would let a
// texture name forge a line or drive the terminal. progress.cpp draws its line with
// the terminal's own escapes and prints no name.
TEST(CodeShape, TheLanterneCommandPrintsThroughSay) {
    const std::regex direct(R"(\bstd::(printf|fprintf|fputs|puts|cout|cerr)\b)");
    int scanned = 0;
    for (const fs::path& path : sources_under("programs/lanterne")) {
        const std::string name = source_name(path);
        if (name == "programs/lanterne/say.cpp" || name == "programs/lanterne/progress.cpp")
            continue;
        ++scanned;
        int number = 0;
        for (const std::string& line : lines_of(path)) {
            ++number;
            if (std::regex_search(line, direct))
                ADD_FAILURE() << name << ":" << number << ": prints without say(): " << line;
        }
    }
    EXPECT_GT(scanned, 20); // the scan found the command's files
}

// The scanner itself: a long function is found, a table is not a function.
TEST(CodeShape, TheScannerMeasuresAFunctionAndSkipsATable) {
    const fs::path scratch = fs::temp_directory_path() / "lanterne_code_shape_probe.cpp";
    {
        std::ofstream out(scratch);
        out << "const int table[] = {\n  1,\n  2,\n};\n"
            << "int f(int a,\n      int b) {\n  if (a) {\n    return \"}\"[0];\n  }\n"
            << "  return b; // }\n}\n";
    }
    const std::vector<Function> found = functions_of(scratch, "probe");
    fs::remove(scratch);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].line, 5);
    EXPECT_EQ(found[0].length, 7);
}

} // namespace
