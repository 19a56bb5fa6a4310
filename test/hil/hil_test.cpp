// Hardware in the loop, end to end: `lagr hil-sim` and an unmodified `lagr run --platform linux`
// as two processes (tools/hil/run_hil.sh starts both), GPS and IMU bytes over ptys, CAN frames
// and MJPEG pairs over unix sockets, in real time. A close goal on an open lane: the robot must
// move toward it and the controller print its result line. Then the faults over the real links:
// the simulator closes its camera sockets, or its CAN end, while the robot drives, and the
// controller must bring it to rest with a clear log line.
//
// A recorded HIL run (`--log`) replays with no mismatch: every wheel command, every map hash
// and the threaded long range's schedule; `lagr log info` lists the device thread's serial and
// CAN streams; a tampered command in a copy of the log is caught.
//
// Real time on a shared machine: each scenario takes 15-30 s of wall time, so the figures vary
// from run to run; the assertions leave room for that and the test prints what it measured.
#include <fcntl.h>
#include <sys/wait.h>
#include <stdlib.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "log/log_format.h"
#include "log/log_reader.h"
#include "log/log_streams.h"
#include "test/support/built_lagr.h"
#include "test/support/lane_course.h"
#include "test/support/test_util.h"

namespace lagr {
namespace {

// Open short grass and a wide dirt lane east; the goal is moved along it per scenario.
bool ptys_available() {
  const int m = posix_openpt(O_RDWR | O_NOCTTY);
  if (m < 0) return false;
  close(m);
  return true;
}

struct HilRun {
  int status = -1;
  std::string out, run_log, sim_log;
};

HilRun run_hil(const std::string& name, const std::string& extra) {
  HilRun r;
  const std::string dir = testing::scratch_dir("hil_" + name);
  const std::string course = dir + "/hil-lane.course";
  EXPECT_TRUE(testing::write_file(course, testing::lane_course_text("hil-lane", 45, 70)));
  const std::string cmd = "tools/hil/run_hil.sh --lagr " + testing::built_lagr_path() + " --course " + course + " --run-dir " +
                          dir + "/run --keep " + extra + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) r.out += buf;
  r.status = pclose(p);
  r.run_log = testing::read_file(dir + "/run/run.log");
  r.sim_log = testing::read_file(dir + "/run/sim.log");
  return r;
}

// The value after `key=` on the first line that starts with `prefix`, or -1.
double field(const std::string& text, const std::string& prefix, const std::string& key) {
  size_t at = 0;
  while ((at = text.find(prefix, at)) != std::string::npos) {
    if (at == 0 || text[at - 1] == '\n') break;
    ++at;
  }
  if (at == std::string::npos) return -1;
  const size_t eol = text.find('\n', at);
  const std::string line = text.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
  const size_t k = line.find(" " + key + "=");
  if (k == std::string::npos) return -1;
  return atof(line.c_str() + k + key.size() + 2);
}

#define LAGR_REQUIRE_HIL()                                                                 \
  LAGR_SKIP_UNDER_EMULATION();                                                             \
  if (!ptys_available()) {                                                                 \
    printf("skip: %s: no pseudo-terminals here (posix_openpt failed)\n",                  \
           ::testing::UnitTest::GetInstance()->current_test_info()->name());              \
    GTEST_SKIP() << "no ptys";                                                             \
  }                                                                                        \
  if (!testing::file_exists(testing::built_lagr_path())) {                                 \
    printf("skip: %s: %s is not built\n",                                                  \
           ::testing::UnitTest::GetInstance()->current_test_info()->name(),                 \
           testing::built_lagr_path().c_str());                                            \
    GTEST_SKIP() << "no lagr binary";                                                      \
  }

TEST(Hil, TheControllerDrivesTheSimulatorOverRealLinksTowardACloseGoal) {
  LAGR_REQUIRE_HIL();
  const HilRun r = run_hil("drive", "--goal-along-m 8 --time-limit-s 30");
  printf("%s", r.out.c_str());
  // The controller's own result line, as a simulated run prints it.
  ASSERT_NE(r.out.find("\nresult: course=hil-lane long_range=on goal="), std::string::npos) << r.out << r.run_log;
  // Every link carried traffic: fixes, IMU samples, odometry from the drives, stereo pairs.
  EXPECT_GT(field(r.run_log, "vehicle:", "gps_fixes"), 20) << r.run_log;
  EXPECT_GT(field(r.run_log, "vehicle:", "imu_samples"), 1000) << r.run_log;
  EXPECT_GT(field(r.run_log, "vehicle:", "odometry"), 200) << r.run_log;
  EXPECT_GT(field(r.run_log, "latency:", "pairs"), 20) << r.run_log;
  // The long range ran in its worker thread and its results reached the short range.
  EXPECT_GT(field(r.run_log, "long_range: threaded=on", "frames_run"), 5) << r.run_log;
  EXPECT_GT(field(r.run_log, "long_range: threaded=on", "results"), 5) << r.run_log;
  // The robot (the simulator's truth) moved at least 4 m of the 8 toward the goal.
  const double to_goal = field(r.sim_log, "hil-sim: result:", "to_goal_m");
  ASSERT_GE(to_goal, 0) << r.sim_log;
  EXPECT_LT(to_goal, 4.0) << r.sim_log;
  EXPECT_GT(field(r.sim_log, "hil-sim: result:", "distance_m"), 3.0) << r.sim_log;
}

TEST(Hil, ClosingTheCameraSocketsStopsTheRobotWithALogLine) {
  LAGR_REQUIRE_HIL();
  const HilRun r = run_hil("camera_fault", "--time-limit-s 18 --kill-cameras-at-s 11");
  printf("%s", r.out.c_str());
  EXPECT_NE(r.run_log.find("lagr: error: safety: camera head"), std::string::npos) << r.run_log;
  EXPECT_NE(r.run_log.find("camera lost"), std::string::npos) << r.run_log;
  const double speed = field(r.sim_log, "hil-sim: fault", "speed_mps");
  const double rest = field(r.sim_log, "hil-sim: fault", "rest_after_s");
  printf("camera fault: speed at the fault %.2f m/s, at rest %.2f s later\n", speed, rest);
  EXPECT_GT(speed, 0.1) << "the robot should be driving when the cameras go\n" << r.sim_log;
  EXPECT_GE(rest, 0.0) << r.sim_log;
  EXPECT_LT(rest, 3.0) << r.sim_log;
}

TEST(Hil, ClosingTheCanPeerStopsTheRobotWithALogLine) {
  LAGR_REQUIRE_HIL();
  const HilRun r = run_hil("can_fault", "--time-limit-s 18 --kill-can-at-s 11");
  printf("%s", r.out.c_str());
  EXPECT_NE(r.run_log.find("CAN peer lost"), std::string::npos) << r.run_log;
  EXPECT_NE(r.run_log.find(": stopping"), std::string::npos) << r.run_log;
  const double speed = field(r.sim_log, "hil-sim: fault", "speed_mps");
  const double rest = field(r.sim_log, "hil-sim: fault", "rest_after_s");
  printf("CAN fault: speed at the fault %.2f m/s, at rest %.2f s later\n", speed, rest);
  EXPECT_GT(speed, 0.1) << r.sim_log;
  EXPECT_GE(rest, 0.0) << r.sim_log;
  EXPECT_LT(rest, 3.0) << r.sim_log;
}

// The output of `lagr ARGS` (stdout and stderr) and its exit status.
int lagr_output(const std::string& args, std::string* out) {
  FILE* p = popen((testing::built_lagr_path() + " " + args + " 2>&1").c_str(), "r");
  if (p == nullptr) return -1;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) *out += buf;
  const int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(Hil, ARecordedRunReplaysBitForBitAndItsLogListsTheDeviceStreams) {
  LAGR_REQUIRE_HIL();
  const std::string dir = testing::scratch_dir("hil_replay");
  const std::string log = dir + "/log";
  ASSERT_EQ(system(("rm -rf " + log + " " + dir + "/tampered").c_str()), 0);
  const HilRun r = run_hil("replay", "--goal-along-m 8 --time-limit-s 15 --log " + log);
  printf("%s", r.out.c_str());
  ASSERT_NE(r.out.find("\nresult: course=hil-lane long_range=on goal="), std::string::npos) << r.out << r.run_log;
  EXPECT_NE(r.run_log.find("log: " + log + "/lagr.log: "), std::string::npos) << r.run_log;

  std::string info;
  EXPECT_EQ(lagr_output("log info " + log, &info), 0) << info;
  printf("%s", info.c_str());
  for (const char* stream : {"stream camera ", "stream vehicle_in ", "stream wheel_command ", "stream map_hash ",
                             "stream long_range_schedule ", "stream gps_read ", "stream imu_read ", "stream imu_write ",
                             "stream can_receive ", "stream can_send "})
    EXPECT_NE(info.find(stream), std::string::npos) << stream << "\n" << info;
  EXPECT_NE(info.find("log: " + log + "/devices.log "), std::string::npos) << info;

  std::string rep;
  const int rc = lagr_output("replay " + log + " --out " + dir + "/replay", &rep);
  printf("%s", rep.c_str());
  EXPECT_EQ(rc, 0) << rep;
  EXPECT_NE(rep.find(" mismatched=0 "), std::string::npos) << rep;
  const std::string json = testing::read_file(dir + "/replay/replay.json");
  // Everything the live loop sent and hashed was compared: as many as the log holds.
  EXPECT_EQ(field(info, "stream wheel_command", "records"),
            atof(json.c_str() + json.find("\"wheel_commands_compared\": ") + 27))
      << info << json;
  EXPECT_GT(field(info, "stream wheel_command", "records"), 100) << info;
  EXPECT_EQ(field(info, "stream map_hash", "records"), atof(json.c_str() + json.find("\"map_hashes_compared\": ") + 23))
      << info << json;
  EXPECT_GT(field(info, "stream map_hash", "records"), 5) << info;
  EXPECT_GT(field(rep, "replay:", "schedule_events"), 10) << rep;

  // A copy with the 50th command changed by 1 mm/s (its CRC re-made) is caught.
  std::string bytes = testing::read_file(log + "/lagr.log");
  logfmt::LogReader reader(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  logfmt::RecordView v;
  logfmt::LogDamage d;
  int seen = 0;
  std::vector<logfmt::RecordView> commands;
  while (reader.next(&v, &d) == logfmt::ReadEvent::kRecord)
    if (v.header.stream == logfmt::kWheelCommand) commands.push_back(v);
  ASSERT_GT(commands.size(), 50u);
  {
    const logfmt::RecordView& c = commands[49];
    uint8_t* rec = reinterpret_cast<uint8_t*>(&bytes[c.offset]);
    float left;
    std::memcpy(&left, rec + logfmt::kHeaderBytes + 9, 4);
    left += 0.001f;
    std::memcpy(rec + logfmt::kHeaderBytes + 9, &left, 4);
    logfmt::encode_header(logfmt::kWheelCommand, c.header.t_us, rec + logfmt::kHeaderBytes, c.header.payload_bytes, rec);
    ++seen;
  }
  const std::string tdir = dir + "/tampered";
  ASSERT_EQ(system(("mkdir -p " + tdir).c_str()), 0);
  ASSERT_TRUE(testing::write_file(tdir + "/lagr.log", bytes));
  std::string trep;
  EXPECT_EQ(lagr_output("replay " + tdir + " --out " + tdir + "/replay", &trep), 1) << trep;
  EXPECT_NE(trep.find("first mismatch: wheel_command at offset"), std::string::npos) << trep;
  EXPECT_EQ(seen, 1);
}

}  // namespace
}  // namespace lagr
