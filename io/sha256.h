#pragma once
// SHA-256 digests (OpenSSL), so that a result names exactly the scene it came from.

#include <filesystem>
#include <string>
#include <string_view>

namespace hrad {

std::string sha256_hex(std::string_view bytes);
// Of a file's bytes; throws naming the file if it cannot be read.
std::string sha256_hex_of_file(const std::filesystem::path& path);

}  // namespace hrad
