#include "dodge/core/paths.hpp"

#include <cstdlib>

namespace dodge {

std::filesystem::path defaultPolicyPath() {
  if (const char* env = std::getenv("DODGE_POLICY"); env != nullptr && *env != '\0') return env;
  return std::filesystem::path(DODGE_SOURCE_DIR) / "configs" / "policy" / "dodge.policy";
}

}  // namespace dodge
