// A DDS domain id that no other process on this host is using for the same purpose: tests and
// the experiment runner each lease one, so parallel runs never share a domain (a random pick
// collides now and then, and two robots on one domain then answer each other's states).
// The lease is an flock on /tmp/hexapod-dds-domain-<id>.lock, released when the lease is
// destroyed or the process ends, so a killed process never leaves a stale one.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>

namespace hexapod::proc {

class DomainLease {
 public:
  // Leases a free id in [first, last], starting the search at a random point.
  DomainLease(std::uint32_t first, std::uint32_t last) {
    const std::uint32_t n = last - first + 1;
    const std::uint32_t start = static_cast<std::uint32_t>(std::random_device{}() % n);
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t id = first + (start + k) % n;
      const std::string path = "/tmp/hexapod-dds-domain-" + std::to_string(id) + ".lock";
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        fd_ = fd;
        id_ = id;
        return;
      }
      ::close(fd);
    }
    throw std::runtime_error("no free DDS domain id in " + std::to_string(first) + ".." + std::to_string(last));
  }
  ~DomainLease() {
    if (fd_ >= 0) ::close(fd_);
  }
  DomainLease(DomainLease&& o) noexcept : fd_(o.fd_), id_(o.id_) { o.fd_ = -1; }
  DomainLease& operator=(DomainLease&&) = delete;
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;

  std::uint32_t id() const { return id_; }

 private:
  int fd_ = -1;
  std::uint32_t id_ = 0;
};

}  // namespace hexapod::proc
