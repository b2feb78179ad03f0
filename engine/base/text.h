// Numbers as messages print them.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace lanterne {

// A number the way JSON would write it, without a needless ".0": 0.05, 100, 1e+30.
inline std::string format_number(double value) {
    if (std::isfinite(value) && value == std::floor(value) && std::fabs(value) < 1e15)
        return std::to_string(static_cast<long long>(value));
    if (!std::isfinite(value))
        return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
    return nlohmann::json(value).dump();
}

} // namespace lanterne
