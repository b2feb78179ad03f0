// The JSON Schemas (draft 2020-12) of scene files and capture scripts, for editors to
// complete keys and flag mistakes as you type. They are generated from the key tables
// the loader validates with, so the committed configs/schema/*.schema.json files are
// these texts (a test compares them).
#pragma once

#include <string>

namespace lanterne {

// Pretty-printed JSON, two-space indent, ending in a newline.
std::string scene_schema_text();
std::string capture_schema_text();

} // namespace lanterne
