// The UDP ports a process has bound, from /proc without joining its network traffic: its socket
// inodes (/proc/PID/fd) matched against /proc/net/udp. A test waits on "this participant has bound
// its ports" (Fast DDS picks a participant id by the first free port) instead of a fixed time.
#pragma once

#include <sys/types.h>
#include <unistd.h>

#include <dirent.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace hexapod::test {

inline std::set<unsigned> udp_ports_of(pid_t pid) {
  std::set<std::string> inodes;
  const std::string dir = "/proc/" + std::to_string(pid) + "/fd";
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      char target[128];
      const ssize_t n = ::readlink((dir + "/" + e->d_name).c_str(), target, sizeof target - 1);
      if (n <= 0) continue;
      const std::string t(target, static_cast<std::size_t>(n));
      if (t.rfind("socket:[", 0) == 0) inodes.insert(t.substr(8, t.size() - 9));
    }
    ::closedir(d);
  }
  std::set<unsigned> ports;
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream in(line);
    std::string sl, local, remote, st, queues, timer, retr, uid, timeout, inode;
    if (!(in >> sl >> local >> remote >> st >> queues >> timer >> retr >> uid >> timeout >> inode)) continue;
    const auto colon = local.find(':');
    if (colon == std::string::npos || inodes.count(inode) == 0) continue;
    ports.insert(static_cast<unsigned>(std::stoul(local.substr(colon + 1), nullptr, 16)));
  }
  return ports;
}

// True when pid has bound a UDP port in [first, last].
inline bool has_udp_port_in(pid_t pid, unsigned first, unsigned last) {
  for (unsigned p : udp_ports_of(pid))
    if (p >= first && p <= last) return true;
  return false;
}

}  // namespace hexapod::test
