#pragma once
// Outputs appear whole or not at all: each is written under a temporary name in the same
// directory and renamed over its final name only once complete.

#include <filesystem>
#include <functional>

namespace hrad {

// Runs write(temporary) and renames temporary to path; on any failure (write throws, or leaves
// no file) the temporary is removed, path is untouched, and the error propagates.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& temporary)>& write);

// Creates dir if needed and proves it writable, so that a run fails before its work, not after.
void require_writable_directory(const std::filesystem::path& dir);

}  // namespace hrad
