#pragma once

#define GNEP_VERSION_MAJOR 0
#define GNEP_VERSION_MINOR 1
#define GNEP_VERSION_PATCH 0

namespace gnep {
inline constexpr const char* kVersion = "0.1.0";
}  // namespace gnep
