// The files and folders the program ships with, found wherever it runs from.
#pragma once

#include <string>

namespace lanterne::app {

// A file or folder the program ships with (`relative` to the source tree's root:
// "configs/tutorial.json", "content"): from the working directory first when
// `working_directory_first`, then beside the executable (<exe dir>/../, as
// build/lanterne sees the tree), in the installed layout
// (<exe dir>/../share/lanterne/), and in the source tree the executable was
// built from (a build folder made anywhere, `cmake -B /elsewhere`). The first
// candidate when none exists, so that the error names a path the user knows.
std::string resource_path(const std::string& relative, bool working_directory_first);
// configs/tutorial.json, through resource_path.
std::string default_scene();

} // namespace lanterne::app
