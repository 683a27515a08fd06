// Pseudo-terminal and signal plumbing shared by the two device emulators.
#pragma once

#include <csignal>
#include <cstdio>
#include <string>

namespace hexapod::emulator {

// The device side of a pty. The emulator keeps its own slave descriptor open (raw mode) so
// that the line discipline never echoes and a client may close and reopen the port.
struct Pty {
  int master = -1;
  int slave = -1;
  std::string path;  // /dev/pts/N, what the client opens
  std::string link;  // optional symlink to path, removed on close
  ~Pty();
};

bool open_pty(Pty& pty, const std::string& link, std::string& error);

// SIGINT / SIGTERM set this flag (no SA_RESTART, so blocking calls return with EINTR).
extern volatile std::sig_atomic_t g_stop;
void install_stop_handlers();

// A device answers whatever the host's load: with priority > 0 the emulator asks for SCHED_FIFO
// at that priority (above the services' 50 and 49, which otherwise starve it on a loaded host:
// 48 ms without a wake-up measured at the gateway's start-up). Returns false (and the emulator
// runs on as it is) where the scheduler refuses.
bool try_realtime(int priority);

// What both emulators do before serving: open --log (append; nullptr when empty), install the
// stop handlers, open the pty. Returns 0, or the exit code after printing why: 2 for the log
// file, 1 for the pty.
int start_device(const char* program, const std::string& log_path, const std::string& link, std::FILE*& log, Pty& pty);

// Monotonic seconds.
double now_s();

// Writes everything, dropping what does not fit within timeout_ms (nobody reads the port).
bool write_master(int fd, const unsigned char* data, std::size_t n, int timeout_ms);

}  // namespace hexapod::emulator
