#include "dodge/core/exit_status.hpp"

#include "dodge/core/error.hpp"

namespace dodge::exit_status {

int of(const std::exception& e) {
  if (dynamic_cast<const UsageError*>(&e) != nullptr) return kUsage;
  if (dynamic_cast<const Error*>(&e) != nullptr) return kFailed;
  return kInternal;
}

}  // namespace dodge::exit_status
