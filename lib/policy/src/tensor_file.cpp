#include "dodge/policy/tensor_file.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>

#include "dodge/core/error.hpp"
#include "dodge/core/hash.hpp"

namespace dodge::policy {
namespace {

static_assert(std::endian::native == std::endian::little, "the tensor file codec assumes a little-endian host");

constexpr char kMagic[8] = {'D', 'O', 'D', 'G', 'E', 'P', 'O', 'L'};
constexpr std::size_t kMaxName = 256;
constexpr std::size_t kMaxRank = 4;
constexpr std::uint64_t kMaxValues = 1ULL << 28;  // 1 GiB of floats: far beyond any policy

std::uint64_t fnv1a(const std::uint8_t* data, std::size_t size) {
  Fnv1a h;
  h.bytes(data, size);
  return h.value();
}

class Writer {
 public:
  template <typename T>
  void put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void putName(const std::string& s) {
    put(static_cast<std::uint16_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  void putTensors(const std::vector<Tensor>& tensors) {
    put(static_cast<std::uint32_t>(tensors.size()));
    for (const Tensor& t : tensors) {
      putName(t.name);
      put(static_cast<std::uint8_t>(t.shape.size()));
      for (int d : t.shape) put(static_cast<std::uint32_t>(d));
      for (float v : t.data) put(v);
    }
  }
  std::vector<std::uint8_t> bytes;
};

class Reader {
 public:
  Reader(const std::vector<std::uint8_t>& bytes, std::size_t end, const std::string& source)
      : bytes_(bytes), end_(end), source_(source) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source_ + ": byte " + std::to_string(pos_) + ": " + what);
  }
  template <typename T>
  T get(const char* what) {
    if (end_ - pos_ < sizeof(T)) {
      fail(std::string(what) + ": expected " + std::to_string(sizeof(T)) + " more bytes, found " +
           std::to_string(end_ - pos_) + " (the file is truncated)");
    }
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string getName(const char* what) {
    const auto n = get<std::uint16_t>(what);
    if (n == 0 || n > kMaxName) fail(std::string(what) + ": expected a name of 1 to " + std::to_string(kMaxName) + " bytes, found length " + std::to_string(n));
    if (end_ - pos_ < n) fail(std::string(what) + ": name runs past the end of the file");
    std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::vector<Tensor> getTensors(const char* what) {
    const auto count = get<std::uint32_t>(what);
    if (count > 10000) fail(std::string(what) + ": expected at most 10000 tensors, found " + std::to_string(count));
    std::vector<Tensor> out(count);
    for (Tensor& t : out) {
      t.name = getName("tensor name");
      const auto rank = get<std::uint8_t>("tensor rank");
      if (rank == 0 || rank > kMaxRank) {
        fail("tensor '" + t.name + "': expected rank 1 to " + std::to_string(kMaxRank) + ", found " + std::to_string(rank));
      }
      std::uint64_t values = 1;
      for (std::uint8_t r = 0; r < rank; ++r) {
        const auto dim = get<std::uint32_t>("tensor dimension");
        if (dim == 0 || dim > kMaxValues) fail("tensor '" + t.name + "': dimension " + std::to_string(r) + " is " + std::to_string(dim));
        values *= dim;
        if (values > kMaxValues) fail("tensor '" + t.name + "': more than " + std::to_string(kMaxValues) + " values");
        t.shape.push_back(static_cast<int>(dim));
      }
      if ((end_ - pos_) / sizeof(float) < values) {
        fail("tensor '" + t.name + "': expected " + std::to_string(values) + " floats, found " +
             std::to_string((end_ - pos_) / sizeof(float)) + " (the file is truncated)");
      }
      t.data.resize(values);
      std::memcpy(t.data.data(), bytes_.data() + pos_, values * sizeof(float));
      pos_ += values * sizeof(float);
    }
    return out;
  }
  std::size_t pos() const { return pos_; }
  void seek(std::size_t p) { pos_ = p; }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t end_;
  const std::string& source_;
  std::size_t pos_ = 0;
};

}  // namespace

const Tensor* TensorFile::find(const std::string& name) const {
  for (const Tensor& t : tensors) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

std::vector<std::uint8_t> encodeTensorFile(const TensorFile& file) {
  Writer w;
  w.bytes.insert(w.bytes.end(), std::begin(kMagic), std::end(kMagic));
  w.put(kTensorFileVersion);
  w.put(static_cast<std::uint32_t>(file.fields.size()));
  for (const auto& [name, value] : file.fields) {
    w.putName(name);
    w.put(value);
  }
  w.putTensors(file.tensors);
  w.putTensors(file.tests);
  w.put(fnv1a(w.bytes.data(), w.bytes.size()));
  return std::move(w.bytes);
}

TensorFile decodeTensorFile(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw InputError(source + ": byte 0: magic: expected \"DODGEPOL\" (a dodge policy file), found something else");
  }
  if (bytes.size() < sizeof(kMagic) + 4 + 8) throw InputError(source + ": expected a header and a checksum, found only " + std::to_string(bytes.size()) + " bytes");
  const std::size_t body = bytes.size() - sizeof(std::uint64_t);
  Reader r(bytes, body, source);
  r.seek(sizeof(kMagic));
  const auto version = r.get<std::uint32_t>("version");
  if (version != kTensorFileVersion) {
    r.seek(sizeof(kMagic));
    r.fail("version: expected " + std::to_string(kTensorFileVersion) + ", found " + std::to_string(version));
  }
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + body, sizeof stored);
  const std::uint64_t actual = fnv1a(bytes.data(), body);
  if (stored != actual) {
    throw InputError(source + ": checksum: expected " + std::to_string(actual) + " (computed over the file), found " +
                     std::to_string(stored) + "\nhint: the file is corrupt or was cut short; re-copy it");
  }
  TensorFile file;
  const auto fields = r.get<std::uint32_t>("field count");
  if (fields > 1000) r.fail("field count: expected at most 1000, found " + std::to_string(fields));
  for (std::uint32_t i = 0; i < fields; ++i) {
    std::string name = r.getName("field name");
    file.fields[name] = r.get<std::int64_t>("field value");
  }
  file.tensors = r.getTensors("tensor count");
  file.tests = r.getTensors("test tensor count");
  if (r.pos() != body) r.fail("expected the checksum, found " + std::to_string(body - r.pos()) + " extra bytes");
  return file;
}

void writeTensorFile(const std::filesystem::path& path, const TensorFile& file) {
  const auto bytes = encodeTensorFile(file);
  // Write beside the target and rename, so a crash mid-write never leaves a half file behind.
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw InputError(tmp.string() + ": cannot write the policy file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path.string() + ": cannot replace the policy file: " + ec.message());
}

TensorFile readTensorFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": policy file: expected an existing readable file, found nothing there");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return decodeTensorFile(bytes, path.string());
}

}  // namespace dodge::policy
