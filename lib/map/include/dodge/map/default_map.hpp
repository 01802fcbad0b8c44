#pragma once
// The map used when a command is given none: configs/maps/yard.txt, compiled into the binary so
// the main job runs on a fresh machine without any files.

#include <string_view>

namespace dodge::map {

// Text-map contents of configs/maps/yard.txt.
std::string_view defaultMapText();
// The name messages and reports use for it.
inline constexpr std::string_view kDefaultMapName = "yard (embedded configs/maps/yard.txt)";

}  // namespace dodge::map
