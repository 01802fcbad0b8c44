#pragma once
// A trained policy on disk: the tensor container (tensor_file.hpp) with the configuration as
// fields, every parameter tensor by name, and embedded test vectors. The test vectors are the
// action probabilities of the first decisions on a fixed small terrain, recorded when the file
// was written; loading replays those decisions and refuses the file if the network it builds
// does not reproduce them, so a file that loads is a file that behaves as trained.

#include <filesystem>
#include <string>

#include "dodge/core/paths.hpp"
#include "dodge/policy/policy_net.hpp"
#include "dodge/policy/tensor_file.hpp"

namespace dodge::policy {

// Format 1: no format field; heuristic guidance on every candidate (PolicyConfig::guide_held).
// Format 2 adds the fields `format` and `guide_held`; format 3 `lookahead_side` (f from the
// grid's size, EnvConfig::lookahead_side; 0 in earlier formats); format 4 `turn_order`
// (EnvConfig::turn_order: 0 ids, 1 fewest free candidates first; ids in earlier formats); format
// 5 `lazy_with_free` (PolicyConfig::lazy_with_free; 1 in earlier formats).
inline constexpr int kPolicyFormat = 5;

struct LoadedPolicy {
  PolicyConfig config;
  PolicyParams<float> params;
  std::string source;
};

// Fields, parameters and freshly recorded test vectors.
TensorFile encodePolicy(const PolicyConfig& config, const PolicyParams<float>& params);
void savePolicy(const std::filesystem::path& path, const PolicyConfig& config, const PolicyParams<float>& params);

// Throws dodge::InputError naming the file and, for a tensor problem, the tensor with the shape
// expected and found; for a test-vector mismatch, the decision and the probabilities.
LoadedPolicy decodePolicy(const TensorFile& file, const std::string& source);
LoadedPolicy loadPolicy(const std::filesystem::path& path);

// The parameters as tensors (name, shape, values) and back; used by checkpoints too.
std::vector<Tensor> paramsToTensors(const PolicyParams<float>& params, const std::string& prefix);
// Fills `params` (already sized for its config) from the tensors named prefix + name; throws
// InputError naming the tensor that is missing or has another shape.
void tensorsToParams(const TensorFile& file, const std::string& prefix, const std::string& source,
                     PolicyParams<float>& params);

// The default policy file (dodge/core/paths.hpp).
using dodge::defaultPolicyPath;

}  // namespace dodge::policy
