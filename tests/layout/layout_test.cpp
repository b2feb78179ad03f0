// The floors of the engine (docs/architecture.md): each folder under engine/ is one
// library, and what it may use is written twice on purpose, once as its link line in
// CMakeLists.txt and once here as its rule. The test fails when a link line reaches a
// module its rule forbids, when a folder has no rule or no library, and when a file
// includes a header of a module its library does not link (the shared include root
// would otherwise let any file include anything).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using Modules = std::map<std::string, std::set<std::string>>;

// What each module may use, from the bottom floor up. Nothing here names a module
// above it: an arrow back up would be a loop in disguise.
const Modules& rules() {
    static const Modules table = {
        {"base", {}},
        {"geometry", {"base"}},
        {"scene", {"geometry", "base"}},
        {"io", {"scene", "geometry", "base"}},
        {"content", {"io", "scene", "geometry", "base"}},
        {"shaders", {"scene", "geometry", "base"}},
        {"frontend", {"shaders", "scene", "geometry", "base"}},
        {"gl", {"base"}},
        // Never io, reference or report: the back end is given plans, not files.
        {"backend", {"frontend", "shaders", "gl", "scene", "geometry", "base"}},
        // The one place where the front end and the back end meet.
        {"renderer", {"backend", "frontend", "shaders", "gl", "scene", "geometry", "base"}},
        {"reference", {"scene", "geometry", "base"}},
        {"report", {"reference", "frontend", "shaders", "scene", "geometry", "base"}},
    };
    return table;
}

// "name: use use ..." per line, as CMakeLists.txt writes them.
Modules read_link_lines(const std::string& path) {
    Modules modules;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        const auto colon = line.find(':');
        if (colon == std::string::npos)
            continue;
        std::set<std::string>& uses = modules[line.substr(0, colon)];
        std::istringstream words(line.substr(colon + 1));
        for (std::string word; words >> word;)
            uses.insert(word);
    }
    return modules;
}

std::set<std::string> reachable(const Modules& modules, const std::string& from) {
    std::set<std::string> seen;
    std::vector<std::string> todo = {from};
    while (!todo.empty()) {
        const std::string m = todo.back();
        todo.pop_back();
        auto found = modules.find(m);
        if (found == modules.end())
            continue;
        for (const std::string& use : found->second)
            if (seen.insert(use).second)
                todo.push_back(use);
    }
    return seen;
}

std::string joined(const std::set<std::string>& names) {
    std::string out;
    for (const std::string& n : names)
        out += (out.empty() ? "" : ", ") + n;
    return out.empty() ? "nothing" : out;
}

TEST(Layout, EveryEngineFolderIsALibraryWithARule) {
    const Modules links = read_link_lines(LANTERNE_MODULE_LINES);
    ASSERT_FALSE(links.empty()) << LANTERNE_MODULE_LINES;
    for (const auto& entry : fs::directory_iterator(fs::path(LANTERNE_SOURCE_DIR) / "engine")) {
        if (!entry.is_directory())
            continue;
        const std::string name = entry.path().filename().string();
        EXPECT_TRUE(links.count(name)) << "engine/" << name << " is no library in CMakeLists.txt";
        EXPECT_TRUE(rules().count(name)) << "engine/" << name << " has no rule in " << __FILE__;
    }
    for (const auto& [name, uses] : links)
        EXPECT_TRUE(fs::is_directory(fs::path(LANTERNE_SOURCE_DIR) / "engine" / name))
            << "library lanterne_" << name << " has no folder engine/" << name;
}

TEST(Layout, NoLibraryLinksWhatItsRuleForbids) {
    const Modules links = read_link_lines(LANTERNE_MODULE_LINES);
    for (const auto& [name, uses] : links) {
        auto rule = rules().find(name);
        if (rule == rules().end())
            continue; // reported above
        std::set<std::string> forbidden;
        for (const std::string& m : reachable(links, name))
            if (!rule->second.count(m))
                forbidden.insert(m);
        EXPECT_TRUE(forbidden.empty())
            << "lanterne_" << name << " links " << joined(forbidden)
            << ", which its rule forbids (it may use " << joined(rule->second) << ")";
    }
}

TEST(Layout, TheRulesHaveNoLoop) {
    for (const auto& [name, uses] : rules())
        EXPECT_FALSE(reachable(rules(), name).count(name)) << name << " reaches itself";
}

// Every #include "module/..." of engine/<name>/ names <name> or a module its link
// line reaches, so what compiles is what links.
TEST(Layout, EveryIncludeIsOfAModuleTheLibraryLinks) {
    const Modules links = read_link_lines(LANTERNE_MODULE_LINES);
    const std::regex include(R"re(^\s*#\s*include\s*"([a-z_]+)/)re");
    int files = 0;
    for (const auto& [name, uses] : links) {
        const std::set<std::string> allowed = reachable(links, name);
        const fs::path folder = fs::path(LANTERNE_SOURCE_DIR) / "engine" / name;
        if (!fs::is_directory(folder))
            continue;
        for (const auto& entry : fs::directory_iterator(folder)) {
            ++files;
            std::ifstream in(entry.path());
            std::string line;
            for (int number = 1; std::getline(in, line); ++number) {
                std::smatch m;
                if (!std::regex_search(line, m, include))
                    continue;
                const std::string used = m[1];
                EXPECT_TRUE(used == name || allowed.count(used))
                    << "engine/" << name << "/" << entry.path().filename().string() << ":" << number
                    << ": includes " << used << "/, which lanterne_" << name
                    << " does not link (it links " << joined(allowed) << ")";
            }
        }
    }
    EXPECT_GT(files, 50); // the walk found the engine
}

} // namespace
