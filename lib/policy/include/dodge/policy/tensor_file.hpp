#pragma once
// The binary container of a trained policy (little-endian):
//   magic "DODGEPOL" (8 bytes), u32 version,
//   u32 field count, then per field: u16 name length, name, i64 value   (d, C_l, flags, ...)
//   u32 tensor count, then per tensor: u16 name length, name, u8 rank, u32 dims[rank],
//       f32 data[prod(dims)]                                              (the parameters)
//   u32 test tensor count, same layout                                   (embedded test inputs
//       and their expected outputs, checked at load by the policy)
//   u64 FNV-1a checksum of every byte before it.
// This layer only reads and writes the container; it refuses truncation, a wrong magic,
// version or checksum, and absurd sizes, naming the file, the byte offset and the tensor.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dodge::policy {

inline constexpr std::uint32_t kTensorFileVersion = 1;

struct Tensor {
  std::string name;
  std::vector<int> shape;
  std::vector<float> data;  // row-major, prod(shape) values
};

struct TensorFile {
  std::map<std::string, std::int64_t> fields;
  std::vector<Tensor> tensors;
  std::vector<Tensor> tests;

  // Looks up a tensor by name; nullptr when absent.
  const Tensor* find(const std::string& name) const;
};

std::vector<std::uint8_t> encodeTensorFile(const TensorFile& file);
// `source` names the bytes in messages (usually the path).
TensorFile decodeTensorFile(const std::vector<std::uint8_t>& bytes, const std::string& source);

void writeTensorFile(const std::filesystem::path& path, const TensorFile& file);
TensorFile readTensorFile(const std::filesystem::path& path);

}  // namespace dodge::policy
