#include "resources.h"

#include <filesystem>
#include <system_error>
#include <vector>

namespace lanterne::app {

namespace fs = std::filesystem;

std::string resource_path(const std::string& relative, bool working_directory_first) {
    std::vector<fs::path> candidates;
    if (working_directory_first)
        candidates.push_back(relative);
    // Not argv[0]: it need not be a path (a binary found through PATH).
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        fs::path prefix = exe.parent_path().parent_path();
        candidates.push_back(prefix / relative);
        candidates.push_back(prefix / "share" / "lanterne" / relative);
    }
    // Last, and never named in the error: a path of the build machine.
    const bool none_known = candidates.empty();
    candidates.push_back(fs::path(LANTERNE_SOURCE_DIR) / relative);
    for (const fs::path& candidate : candidates)
        if (fs::exists(candidate, ec))
            return candidate.lexically_normal().string();
    return none_known ? relative : candidates.front().lexically_normal().string();
}

std::string default_scene() {
    return resource_path("configs/tutorial.json", true);
}

} // namespace lanterne::app
