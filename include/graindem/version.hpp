#pragma once
#include <graindem/config.hpp>

namespace graindem {

struct version_info {
  int major, minor, patch;
  const char* text;
};

inline constexpr version_info version{GRAINDEM_VERSION_MAJOR, GRAINDEM_VERSION_MINOR,
                                      GRAINDEM_VERSION_PATCH, GRAINDEM_VERSION_STRING};

}  // namespace graindem
