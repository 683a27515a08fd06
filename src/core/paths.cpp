#include "hexapod/core/paths.hpp"

#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace hexapod {

namespace {

namespace fs = std::filesystem;

std::string installed_next_to_exe(std::string_view rel) {
  std::array<char, 4096> buf{};
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return {};
  const fs::path exe(std::string(buf.data(), static_cast<std::size_t>(n)));
  return (exe.parent_path().parent_path() / "share" / "hexapod_dds" / rel).string();
}

bool exists(const std::string& p) {
  std::error_code ec;
  return !p.empty() && fs::exists(p, ec);
}

}  // namespace

std::string data_path(std::string_view rel) {
  if (const char* dir = std::getenv("HEXAPOD_DATA_DIR"); dir != nullptr && *dir != '\0') {
    if (const std::string p = (fs::path(dir) / rel).string(); exists(p)) return p;
  }
  if (const std::string p = installed_next_to_exe(rel); exists(p)) return p;
  if (const std::string p = (fs::path(HEXAPOD_INSTALL_DATA_DIR) / rel).string(); exists(p)) return p;
  return (fs::path(HEXAPOD_SOURCE_DIR) / rel).string();
}

}  // namespace hexapod
