#pragma once
// Where dodge finds its shipped files when the user names none. Here rather than in the policy
// library so that the mission reader (and the monitor, which reads missions) need no policy code.

#include <filesystem>

namespace dodge {

// The default policy file: $DODGE_POLICY if set, else configs/policy/dodge.policy of the source
// tree this binary was built from.
std::filesystem::path defaultPolicyPath();

}  // namespace dodge
