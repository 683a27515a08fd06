// The emulators as standalone programs: --help, bad options, clean exit on SIGINT/SIGTERM.
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>
#include <sstream>

#include "process.hpp"

using ChildProcess = hexapod::test::PipedChild;

namespace {
std::string first_line(ChildProcess& p) { return p.read_line(std::chrono::milliseconds(3000)); }
}  // namespace

TEST(Emulators, HelpDescribesTheOptions) {
  for (const char* exe : {HEXAPOD_SERVO_EMULATOR, HEXAPOD_IMU_EMULATOR}) {
    ChildProcess p({exe, "--help"});
    const std::string line = first_line(p);
    EXPECT_NE(line.find("Emulated"), std::string::npos) << exe << ": " << line;
    EXPECT_EQ(p.wait(std::chrono::milliseconds(3000)).value_or(-1), 0) << exe;
  }
}

TEST(Emulators, BadOptionsExitNonZero) {
  // wait() is -1 if the program kept running: it must exit, with a usage error.
  for (const std::vector<std::string>& argv :
       {std::vector<std::string>{HEXAPOD_SERVO_EMULATOR, "--ids", "1-x"},
        std::vector<std::string>{HEXAPOD_SERVO_EMULATOR, "--ids", "300"},
        std::vector<std::string>{HEXAPOD_SERVO_EMULATOR, "--error", "14"},
        std::vector<std::string>{HEXAPOD_SERVO_EMULATOR, "--corrupt-rate", "2"},
        std::vector<std::string>{HEXAPOD_IMU_EMULATOR, "--rate", "-5"}}) {
    ChildProcess p(argv);
    const int code = p.wait(std::chrono::milliseconds(3000)).value_or(-1);
    EXPECT_GT(code, 0) << argv[1] << " " << argv[2];
    EXPECT_LT(code, 128) << argv[1] << " " << argv[2];
  }
}

TEST(Emulators, PrintPtyPathAndExitCleanlyOnSignals) {
  for (int sig : {SIGTERM, SIGINT}) {
    for (const char* exe : {HEXAPOD_SERVO_EMULATOR, HEXAPOD_IMU_EMULATOR}) {
      ChildProcess p({exe});
      const std::string path = first_line(p);
      EXPECT_EQ(path.rfind("/dev/pts/", 0), 0u) << exe << " printed '" << path << "'";
      ::kill(p.pid(), sig);
      EXPECT_EQ(p.wait(std::chrono::milliseconds(3000)).value_or(-1), 0) << exe << " after signal " << sig;
    }
  }
}

TEST(Emulators, LinkIsCreatedAndRemoved) {
  const std::string link = ::testing::TempDir() + "hexapod_servo_link";
  ChildProcess p({HEXAPOD_SERVO_EMULATOR, "--link", link});
  const std::string path = first_line(p);
  char target[256] = {};
  ASSERT_GT(::readlink(link.c_str(), target, sizeof target - 1), 0);
  EXPECT_EQ(path, target);
  EXPECT_EQ(p.terminate(std::chrono::seconds(3)), 0);
  EXPECT_NE(::access(link.c_str(), F_OK), 0);
}
