// Durable, atomic replacement of a file: what the solver's outputs and the engine's attempt records are
// written with (docs/architecture.md, "The process boundary"). A tiny library of its own (no numerics), so
// that the engine links it too.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace fsidoe::io {

// Writes `content` to a temporary file beside `path`, fsyncs it, renames it over `path` and fsyncs the
// directory: a reader sees the old file or the whole new one, and after a power cut the new one is there
// once this returned. Throws std::system_error (its code the errno, its message naming the path and the
// step that failed) and removes the temporary file on failure.
void write_atomically(const std::filesystem::path& path, const std::string& content);

// Whether an error means that the device (or a quota) is full: a write that may work once space is freed.
bool is_no_space(const std::error_code& error);

}  // namespace fsidoe::io
