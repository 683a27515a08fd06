#include "hexapod/dds/shm_clean.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <ctime>
#include <string>
#include <vector>

namespace hexapod::dds {
namespace {

// "fastrtps_" + 16 lower-case hex digits + "_el"
bool is_segment_lock(const std::string& name) {
  static const std::string prefix = "fastrtps_", suffix = "_el";
  if (name.size() != prefix.size() + 16 + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  for (std::size_t i = prefix.size(); i < prefix.size() + 16; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(name[i])) || std::isupper(static_cast<unsigned char>(name[i]))) return false;
  return true;
}

long long age_ms(const timespec& now, const timespec& then) {
  return (static_cast<long long>(now.tv_sec) - then.tv_sec) * 1000 + (now.tv_nsec - then.tv_nsec) / 1000000;
}

}  // namespace

int remove_stale_shm_segments(const std::string& dir, std::chrono::milliseconds min_age) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return 0;
  std::vector<std::string> locks;
  while (const dirent* e = ::readdir(d))
    if (is_segment_lock(e->d_name)) locks.emplace_back(e->d_name);
  ::closedir(d);
  int removed = 0;
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);  // the clock of st_mtim
  for (const auto& lock : locks) {
    const std::string path = dir + "/" + lock;
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) continue;
    struct stat st {};
    // Holding the lock while unlinking: an owner cannot appear in between.
    if (::fstat(fd, &st) == 0 && age_ms(now, st.st_mtim) >= min_age.count() && ::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      const std::string segment = path.substr(0, path.size() - 3);
      ::unlink(segment.c_str());
      ::unlink(path.c_str());
      ++removed;
    }
    ::close(fd);
  }
  return removed;
}

}  // namespace hexapod::dds
