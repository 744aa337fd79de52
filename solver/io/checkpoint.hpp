// Checkpoint files: a header (magic, format version, hash of the point file) and the case's state.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace fsidoe::io {

// FNV-1a, 64 bit: ties a checkpoint to the exact bytes of its point file.
std::uint64_t fnv1a_hash(const std::string& bytes);

std::string read_file(const std::string& path);  // throws std::runtime_error when unreadable

// Written atomically.
void write_checkpoint(const std::string& path, std::uint64_t point_hash, const std::string& state);

// The state stored at `path`, or nothing when the file is absent, not a checkpoint, or belongs to
// another point file (a hash mismatch).
std::optional<std::string> read_checkpoint(const std::string& path, std::uint64_t point_hash);

}  // namespace fsidoe::io
