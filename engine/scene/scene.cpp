#include "scene/scene.h"

#include <algorithm>

namespace lanterne {

const std::vector<std::string>& light_type_names() {
    static const std::vector<std::string> names = {"point", "spot", "directional"};
    return names;
}

const std::vector<std::string>& quality_names() {
    static const std::vector<std::string> names = {"fast", "tutorial", "precise"};
    return names;
}

const char* quality_name(Quality quality) {
    return quality_names()[static_cast<std::size_t>(quality)].c_str();
}

bool parse_quality(const std::string& name, Quality* quality) {
    const std::vector<std::string>& names = quality_names();
    auto found = std::find(names.begin(), names.end(), name);
    if (found == names.end())
        return false;
    *quality = static_cast<Quality>(found - names.begin());
    return true;
}

} // namespace lanterne
