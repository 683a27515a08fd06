// Bad configuration given to the real executables (hexapod_gateway, hexapod_control): malformed
// and hostile QoS XML, broken robot descriptions, a rule file with unknown terms. Each must exit 2
// (bad configuration) promptly with a message naming the file and the problem; never crash or hang.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run.hpp"

namespace hexapod::dds::test {
namespace {

using ::testing::HasSubstr;
using std::chrono::seconds;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `text` with the first match of `pattern` replaced; fails the test when nothing matched, so a
// change of config/robot.yaml cannot silently turn a case into a valid file.
std::string edit(const std::string& text, const std::string& pattern, const std::string& replacement) {
  const std::regex re(pattern);
  EXPECT_TRUE(std::regex_search(text, re)) << "pattern '" << pattern << "' not found";
  return std::regex_replace(text, re, replacement, std::regex_constants::format_first_only);
}

class BadConfig : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { setenv("ROS_DOMAIN_ID", std::to_string(random_domain()).c_str(), 1); }
  void TearDown() override {
    for (const auto& f : files_) std::filesystem::remove(f);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = temp_path(name);
    std::ofstream(path) << text;
    files_.push_back(path);
    return path;
  }
  // Runs the executable under test with `args`; it must fail fast, well before --duration.
  RunResult start(std::vector<std::string> args) {
    std::vector<std::string> a{std::string(HEXAPOD_BIN_DIR) + "/" + GetParam(), "--profile", "hexapod_participant_loopback",
                               "--duration", "20"};
    if (std::string(GetParam()) == "hexapod_gateway") a.insert(a.end(), {"--backend", "loopback"});
    a.insert(a.end(), args.begin(), args.end());
    return run(a, seconds(15));
  }
  std::vector<std::string> files_;
};

TEST_P(BadConfig, QosFileWithAnUnclosedTag) {
  const auto path = write("unclosed.xml", edit(read(HEXAPOD_DEFAULT_QOS_FILE), "</participant>", ""));
  const auto r = start({"--qos", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path + "' is not well-formed XML: line"));
}

TEST_P(BadConfig, QosFileThatIsHuge) {
  // 64 MiB of well-formed XML: refused by size before anything parses it.
  std::string text = read(HEXAPOD_DEFAULT_QOS_FILE);
  const std::string filler = "<!-- " + std::string(1 << 20, 'x') + " -->\n";
  std::string big;
  big.reserve(65u << 20);
  for (int i = 0; i < 64; ++i) big += filler;
  text.insert(text.find("<dds"), big);
  const auto path = write("huge.xml", text);
  const auto r = start({"--qos", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path + "' is " + std::to_string(text.size()) + " bytes"));
  EXPECT_THAT(r.output, HasSubstr("larger than the 4 MiB a QoS profile file may have"));
}

TEST_P(BadConfig, QosFileWithAnEntityBomb) {
  // "Billion laughs": nine levels of ten references, 10^9 copies if a parser expanded them.
  std::string dtd = "<!DOCTYPE dds [\n  <!ENTITY lol0 \"lol\">\n";
  for (int i = 1; i <= 9; ++i) {
    dtd += "  <!ENTITY lol" + std::to_string(i) + " \"";
    for (int k = 0; k < 10; ++k) dtd += "&lol" + std::to_string(i - 1) + ";";
    dtd += "\">\n";
  }
  dtd += "]>\n";
  std::string text = edit(read(HEXAPOD_DEFAULT_QOS_FILE), "<name>hexapod_loopback</name>", "<name>&lol9;</name>");
  text.insert(text.find("<dds"), dtd);
  const auto path = write("bomb.xml", text);
  const auto r = start({"--qos", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path + "' has a <!DOCTYPE>"));
}

TEST_P(BadConfig, QosFileWithAnExternalEntity) {
  std::string text = edit(read(HEXAPOD_DEFAULT_QOS_FILE), "<name>hexapod_loopback</name>", "<name>&xxe;</name>");
  text.insert(text.find("<dds"), "<!DOCTYPE dds [ <!ENTITY xxe SYSTEM \"file:///etc/passwd\"> ]>\n");
  const auto path = write("xxe.xml", text);
  const auto r = start({"--qos", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path + "' has a <!DOCTYPE>"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("root:")));  // nothing of /etc/passwd leaked
}

TEST_P(BadConfig, QosProfileWithDdsSecurityPropertiesIsRefused) {
  // A profile's dds.sec.* properties would win over --secure's (Fast DDS takes the first of a
  // name): here a permissions document of the profile's choosing. Security comes from --secure only.
  const std::string props =
      "<name>hexapod_loopback</name>\n        <propertiesPolicy><properties>\n"
      "          <property><name>fastdds.ignored_by_the_check</name><value>1</value></property>\n"
      "          <property><name> dds.sec.access.builtin.Access-Permissions.permissions</name>"
      "<value>file:///tmp/mine.p7s</value></property>\n"
      "        </properties></propertiesPolicy>";
  const auto path = write("dds_sec.xml", edit(read(HEXAPOD_DEFAULT_QOS_FILE), "<name>hexapod_loopback</name>", props));
  const auto r = start({"--qos", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path + "' line "));
  EXPECT_THAT(r.output, HasSubstr("profile 'hexapod_participant_loopback' sets DDS-Security property "
                                  "'dds.sec.access.builtin.Access-Permissions.permissions'"));
  EXPECT_THAT(r.output, HasSubstr("security is configured only by --secure DIR"));
  // The same property in a profile this service does not use is refused too: the file is the unit.
  const auto other = write("dds_sec_other.xml", edit(read(HEXAPOD_DEFAULT_QOS_FILE), "<name>hexapod_loopback_shm</name>",
                                                      "<name>x</name><propertiesPolicy><properties><property><name>"
                                                      "dds.sec.auth.plugin</name><value>builtin.PKI-DH</value>"
                                                      "</property></properties></propertiesPolicy>"));
  const auto r2 = start({"--qos", other});
  EXPECT_EQ(r2.rc, 2) << r2.output;
  EXPECT_THAT(r2.output, HasSubstr("profile 'hexapod_participant_loopback_shm' sets DDS-Security property 'dds.sec.auth.plugin'"));
}

TEST_P(BadConfig, RobotWithAMissingField) {
  const auto path = write("no_mass.yaml", edit(read(HEXAPOD_DEFAULT_ROBOT_FILE), "\nbody_mass:[^\n]*", ""));
  const auto r = start({"--robot", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path));
  EXPECT_THAT(r.output, HasSubstr("body_mass"));
}

TEST_P(BadConfig, RobotWithANanMass) {
  const auto path = write("nan_mass.yaml",
                          edit(read(HEXAPOD_DEFAULT_ROBOT_FILE), "(femur: *\\{[^}]*mass: *)[0-9.]+", "$1.nan"));
  const auto r = start({"--robot", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path));
  EXPECT_THAT(r.output, HasSubstr("femur"));
  EXPECT_THAT(r.output, HasSubstr("mass"));
}

TEST_P(BadConfig, RobotWithJointLimitsReversed) {
  const auto path = write("reversed.yaml", edit(read(HEXAPOD_DEFAULT_ROBOT_FILE),
                                                "coxa: *\\{lower_deg: *-45, *upper_deg: *45",
                                                "coxa:  {lower_deg: 45, upper_deg: -45"));
  const auto r = start({"--robot", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path));
  EXPECT_THAT(r.output, HasSubstr("coxa"));
  EXPECT_THAT(r.output, HasSubstr("lower"));
}

TEST_P(BadConfig, RobotFileThatIsNotYaml) {
  const auto path = write("garbage.yaml", "name: [unclosed\n  body_mass: {{{\n");
  const auto r = start({"--robot", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path + ": not valid YAML"));
}

// The real-time options (docs/stalls.md): a CPU list that cannot be had is a usage error (64) that
// names the CPUs there are; an event log that cannot be written is a configuration error (2).
TEST_P(BadConfig, CpuListNamingACpuThisMachineLacks) {
  const auto r = start({"--cpus", "0,4096"});
  EXPECT_EQ(r.rc, 64) << r.output;
  EXPECT_THAT(r.output, HasSubstr("CPU 4096 does not exist (this machine has 0-"));
}

TEST_P(BadConfig, CpuListThatIsNotAList) {
  for (const char* bad : {"1-0", "a", "0,,1", "-1"}) {
    const auto r = start({"--cpus", bad});
    EXPECT_EQ(r.rc, 64) << bad << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("--cpus")) << bad;
  }
}

TEST_P(BadConfig, RealTimePriorityOutOfRange) {
  const auto r = start({"--rt-priority", "100"});
  EXPECT_EQ(r.rc, 64) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--rt-priority"));
}

// Without CAP_IPC_LOCK and under the default 8 MiB limit, mlockall would succeed and a later
// allocation fail: the service refuses at start instead, naming the limit and the fix.
TEST_P(BadConfig, MlockallWithALockedMemoryLimitTooLow) {
  std::vector<std::string> a{"/usr/bin/setpriv", "--inh-caps=-ipc_lock", "--bounding-set=-ipc_lock", "/usr/bin/prlimit", "--memlock=8388608", "--",
                             std::string(HEXAPOD_BIN_DIR) + "/" + GetParam(), "--profile", "hexapod_participant_loopback",
                             "--duration", "20", "--mlockall"};
  const auto r = run(a, seconds(15));
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--mlockall: the locked-memory limit is 8192 KiB and the process lacks CAP_IPC_LOCK"));
}

// --mlockall locks what the service touches (MCL_ONFAULT), not every mapping whole (each
// thread's 8 MiB stack, Fast DDS's reserved pools). Alone on loopback, 2 s: 98 MB locked before
// (MCL_FUTURE populating every mapping), 22 MB after. The summary says how much is locked in RAM
// at the end; 64 MiB is a bound between the two.
TEST_P(BadConfig, MlockallLocksWhatItTouchesAndTheSummarySaysHowMuch) {
  const std::string summary = temp_path("locked.json");
  files_.push_back(summary);
  std::vector<std::string> a{std::string(HEXAPOD_BIN_DIR) + "/" + GetParam(), "--profile", "hexapod_participant_loopback",
                             "--duration", "2", "--mlockall", "--summary", summary};
  if (std::string(GetParam()) == "hexapod_gateway") a.insert(a.end(), {"--backend", "loopback"});
  const auto r = run(a, seconds(15));
  ASSERT_EQ(r.rc, 0) << r.output;
  const auto j = nlohmann::json::parse(read(summary), nullptr, false);
  ASSERT_TRUE(j.is_object()) << read(summary);
  const long kib = j.value("memory_locked_kib", -1L);
  std::printf("%s --mlockall: %ld KiB locked at the end\n", GetParam(), kib);
  ::testing::Test::RecordProperty("memory_locked_kib", static_cast<int>(kib));
  EXPECT_GT(kib, 0);
  EXPECT_LT(kib, 64L * 1024);
}

TEST_P(BadConfig, EventLogThatCannotBeWritten) {
  const auto r = start({"--event-log", "/nonexistent-dir/events.jsonl"});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cannot write the event log /nonexistent-dir/events.jsonl"));
}

INSTANTIATE_TEST_SUITE_P(Services, BadConfig, ::testing::Values("hexapod_gateway", "hexapod_control"));

// The rule base is the control service's only.
class BadRules : public BadConfig {};

TEST_P(BadRules, FuzzyRuleWithAnUnknownTerm) {
  const auto path = write("unknown_term.fll", edit(read(HEXAPOD_DEFAULT_FUZZY_FILE), "(rule: *if [^ ]+ is )[A-Z]+", "$1HUGE"));
  const auto r = start({"--fuzzy", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path));
  EXPECT_THAT(r.output, HasSubstr("HUGE"));
}

TEST_P(BadRules, FuzzyRuleWithAnUnknownVariable) {
  const auto path = write("unknown_var.fll", edit(read(HEXAPOD_DEFAULT_FUZZY_FILE), "(rule: *if )[A-Za-z_]+", "$1e_z"));
  const auto r = start({"--fuzzy", path});
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr(path));
  EXPECT_THAT(r.output, HasSubstr("e_z"));
}

INSTANTIATE_TEST_SUITE_P(Control, BadRules, ::testing::Values("hexapod_control"));

}  // namespace
}  // namespace hexapod::dds::test
