#include "solver/io/checkpoint.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "solver/io/binary_io.hpp"
#include "solver/io/output.hpp"

namespace fsidoe::io {
namespace {

constexpr char kMagic[8] = {'F', 'S', 'I', 'D', 'O', 'E', 'C', 'K'};
constexpr std::uint32_t kVersion = 2;  // 2: the count of retried coupling steps

}  // namespace

std::uint64_t fnv1a_hash(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_checkpoint(const std::string& path, std::uint64_t point_hash, const std::string& state) {
  std::ostringstream out;
  out.write(kMagic, sizeof kMagic);
  binary::write(out, kVersion);
  binary::write(out, point_hash);
  binary::write(out, state);
  write_atomically(path, out.str());
}

std::optional<std::string> read_checkpoint(const std::string& path, std::uint64_t point_hash) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  std::istringstream in(read_file(path));
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (!in || !std::equal(magic, magic + sizeof magic, kMagic)) return std::nullopt;
  try {
    std::uint32_t version;
    std::uint64_t hash;
    binary::read(in, version);
    binary::read(in, hash);
    if (version != kVersion || hash != point_hash) return std::nullopt;
    std::string state;
    binary::read(in, state);
    return state;
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
}

}  // namespace fsidoe::io
