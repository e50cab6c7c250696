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
  std::string name = ".";  // appended, not "." + ...: GCC 12 warns falsely (-Wrestrict) on the latter
  name.append(path.filename().string()).append(".partial-").append(std::to_string(::getpid()));
  tmp.replace_filename(name);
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
