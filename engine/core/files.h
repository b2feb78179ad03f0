// Writing output files so that a reader never sees half of one: every file the
// engine and the programs write (images, float maps, reports, charts) goes
// through here.
#pragma once

#include <cstddef>
#include <string>

namespace lanterne {

// Writes `size` bytes to a new temporary file in `path`'s folder, then renames
// it over `path`: the target holds either its old content or all of the new.
// On any failure the temporary is removed, `path` is untouched and `error` (when
// not null) says "cannot write PATH: why"; on success `error` is cleared.
bool write_file_atomic(const std::string& path, const void* data, std::size_t size,
                       std::string* error);
bool write_file_atomic(const std::string& path, const std::string& text, std::string* error);

// `stem` + `extension` when no file has that name, else the first free of
// `stem`-2, -3, ... (screenshots taken within one clock tick keep each their own).
std::string first_unused_name(const std::string& stem, const std::string& extension);

} // namespace lanterne
