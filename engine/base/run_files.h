// The files one run reads and writes, so that no output overwrites an input of the
// run or another output of it: `--report scene.json`, `--report out/frame_0000.png`,
// `--out G --expect G`. Names are compared by what they are on disk, not by their
// spelling: out/./frame_0000.png, a hard link or a symlink to the scene are caught.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

namespace lanterne {

class RunFiles {
  public:
    // `role` names the file in the message: "the scene", "--report", "frame \"a\"".
    void input(const std::string& path, const std::string& role);
    void output(const std::string& path, const std::string& role);
    // False, with `error` naming both files and what each is for, when an output is an
    // input or another output. Checked once everything is added, before any work.
    bool check(std::string* error) const;

  private:
    struct File {
        std::string path, role;
        bool is_output;
        // Its identities: its inode when it exists; its folder's inode and its name;
        // its absolute path where the folder does not exist yet.
        std::vector<std::string> keys;
    };
    void add(const std::string& path, const std::string& role, bool is_output);
    std::vector<File> files_;
    std::unordered_multimap<std::string, std::size_t> by_key_; // to the index in files_
};

} // namespace lanterne
