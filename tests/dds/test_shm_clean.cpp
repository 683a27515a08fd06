// remove_stale_shm_segments on a scratch directory: which files it removes and which it keeps.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "hexapod/dds/shm_clean.hpp"

namespace hexapod::dds {
namespace {

class ShmClean : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/hexapod_shm_clean_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  // A file, its modification time `age_s` seconds in the past.
  std::string make(const std::string& name, int age_s) {
    const std::string p = dir_ + "/" + name;
    std::ofstream(p) << "x";
    struct timeval tv[2];
    ::gettimeofday(&tv[0], nullptr);
    tv[0].tv_sec -= age_s;
    tv[1] = tv[0];
    ::utimes(p.c_str(), tv);
    return p;
  }
  bool exists(const std::string& name) const { return ::access((dir_ + "/" + name).c_str(), F_OK) == 0; }

  std::string dir_;
};

TEST_F(ShmClean, RemovesAnOldSegmentWhoseLockIsFree) {
  make("fastrtps_0b7166b9106ba25b", 60);
  make("fastrtps_0b7166b9106ba25b_el", 60);
  EXPECT_EQ(remove_stale_shm_segments(dir_), 1);
  EXPECT_FALSE(exists("fastrtps_0b7166b9106ba25b"));
  EXPECT_FALSE(exists("fastrtps_0b7166b9106ba25b_el"));
}

TEST_F(ShmClean, KeepsASegmentWhoseOwnerHoldsTheLock) {
  make("fastrtps_e502667db4cc3a4c", 60);
  const int fd = ::open(make("fastrtps_e502667db4cc3a4c_el", 60).c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // as Fast DDS does while the participant lives
  EXPECT_EQ(remove_stale_shm_segments(dir_), 0);
  EXPECT_TRUE(exists("fastrtps_e502667db4cc3a4c"));
  EXPECT_TRUE(exists("fastrtps_e502667db4cc3a4c_el"));
  ::close(fd);  // the owner is gone: now it is stale
  EXPECT_EQ(remove_stale_shm_segments(dir_), 1);
  EXPECT_FALSE(exists("fastrtps_e502667db4cc3a4c"));
}

TEST_F(ShmClean, KeepsAYoungSegmentItsOwnerMayBeAboutToLock) {
  make("fastrtps_404fd5fc9068c80d", 0);
  make("fastrtps_404fd5fc9068c80d_el", 0);
  EXPECT_EQ(remove_stale_shm_segments(dir_), 0);
  EXPECT_TRUE(exists("fastrtps_404fd5fc9068c80d_el"));
}

// The lock file's age is its owner's lifetime: a service killed 1 s after its start (a kill
// storm's round) is cleaned up by its own restart.
TEST_F(ShmClean, RemovesTheSegmentOfAParticipantThatLivedOneSecond) {
  make("fastrtps_1c0ffee000000001", 1);
  make("fastrtps_1c0ffee000000001_el", 1);
  EXPECT_EQ(remove_stale_shm_segments(dir_), 1);
  EXPECT_FALSE(exists("fastrtps_1c0ffee000000001_el"));
}

TEST_F(ShmClean, LeavesPortsAndOtherFilesAlone) {
  for (const char* name : {"fastrtps_port7411", "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex", "fastrtps_short_el",
                           "fastrtps_0B7166B9106BA25B_el", "other_0b7166b9106ba25b_el"})
    make(name, 60);
  EXPECT_EQ(remove_stale_shm_segments(dir_), 0);
  EXPECT_TRUE(exists("fastrtps_port7411_el"));
  EXPECT_TRUE(exists("fastrtps_0B7166B9106BA25B_el"));
}

TEST_F(ShmClean, AMissingDirectoryIsNoError) { EXPECT_EQ(remove_stale_shm_segments(dir_ + "/none"), 0); }

}  // namespace
}  // namespace hexapod::dds
