#include "base/run_files.h"

#include <sys/stat.h>

#include <filesystem>
#include <system_error>

namespace lanterne {

namespace {

std::string inode_key(const char* kind, const struct stat& st) {
    return std::string(kind) + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
}

// The identities of `path`: the file's inode (a symlink followed) when it exists, which
// catches a hard link or a symlink to an input; and the directory entry, its folder's
// inode and its last name, which catches two spellings of one name that does not exist
// yet (out/./a.png and out/a.png, or through a symlinked folder). Where the folder does
// not exist either (the output folder is made later), the absolute path, normalized.
std::vector<std::string> identities(const std::string& path) {
    namespace fs = std::filesystem;
    std::vector<std::string> keys;
    struct stat st;
    if (::stat(path.c_str(), &st) == 0)
        keys.push_back(inode_key("file ", st));
    const fs::path p = fs::path(path).lexically_normal();
    std::string name = p.filename().string();
    fs::path folder = p.parent_path();
    if (name.empty() || name == "." || name == "..") // a folder: its own inode says it
        return keys;
    if (folder.empty())
        folder = ".";
    if (::stat(folder.c_str(), &st) == 0) {
        keys.push_back(inode_key("entry ", st) + "/" + name);
        return keys;
    }
    std::error_code ec;
    const fs::path absolute = fs::weakly_canonical(fs::absolute(p, ec), ec);
    keys.push_back("path " + (ec ? p.string() : absolute.lexically_normal().string()));
    return keys;
}

} // namespace

void RunFiles::input(const std::string& path, const std::string& role) {
    add(path, role, false);
}

void RunFiles::output(const std::string& path, const std::string& role) {
    add(path, role, true);
}

void RunFiles::add(const std::string& path, const std::string& role, bool is_output) {
    if (path.empty()) // a scene built in code has no file
        return;
    const std::size_t index = files_.size();
    files_.push_back({path, role, is_output, identities(path)});
    for (const std::string& key : files_.back().keys)
        by_key_.emplace(key, index);
}

bool RunFiles::check(std::string* error) const {
    // The first output sharing an identity with an earlier file: reported with it.
    for (std::size_t i = 0; i < files_.size(); ++i) {
        for (const std::string& key : files_[i].keys) {
            const auto [begin, end] = by_key_.equal_range(key);
            for (auto it = begin; it != end; ++it) {
                const std::size_t j = it->second;
                if (j >= i || (!files_[i].is_output && !files_[j].is_output))
                    continue; // each pair once; two inputs may be one file
                const File& output = files_[i].is_output ? files_[i] : files_[j];
                const File& other = files_[i].is_output ? files_[j] : files_[i];
                if (error)
                    *error = output.role + " " + output.path + " is " + other.role + " " +
                             other.path + (other.is_output ? " as well" : "") +
                             ": an output may not overwrite " +
                             (other.is_output ? "another output" : "an input") +
                             " of the run (name another file)";
                return false;
            }
        }
    }
    return true;
}

} // namespace lanterne
