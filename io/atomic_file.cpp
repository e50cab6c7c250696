#include "io/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace hrad {

namespace fs = std::filesystem;

namespace {
fs::path temporary_for(const fs::path& path) {
  fs::path tmp = path;
  tmp.replace_filename("." + path.filename().string() + ".partial-" + std::to_string(::getpid()));
  return tmp;
}
}  // namespace

void write_atomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  const fs::path tmp = temporary_for(path);
  try {
    write(tmp);
    if (!fs::is_regular_file(tmp)) throw std::runtime_error(path.string() + ": writing failed");
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

void require_writable_directory(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::runtime_error(dir.string() + ": cannot create output directory: " + error.message());
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": output path is not a directory");
  const fs::path probe = temporary_for(dir / "write-probe");
  bool written = static_cast<bool>(std::ofstream(probe) << "probe");
  fs::remove(probe, error);
  if (!written) throw std::runtime_error(dir.string() + ": output directory is not writable");
}

}  // namespace hrad
