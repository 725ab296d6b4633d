#pragma once

#define GWOT_VERSION_MAJOR 0
#define GWOT_VERSION_MINOR 1
#define GWOT_VERSION_PATCH 0

namespace gwot {
/// The library's version, "major.minor.patch".
inline constexpr const char* version_string = "0.1.0";
}  // namespace gwot
