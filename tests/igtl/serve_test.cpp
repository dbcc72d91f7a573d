// A run served over OpenIGTLink (core/igtl/serve.h): the loop closed through the test robot
// (a separate process, tests/igtl/test_robot.cpp) equals the run in process; hostile clients
// stop the run with a STATUS saying why, and never hang the server.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <future>
#include <gtest/gtest.h>
#include <map>
#include <sstream>
#include <thread>

#include "control/plan.h"
#include "io/phantom_file.h"
#include "robot.h"
#include "study/study.h"

extern char** environ;

namespace needlelab::igtlink {
namespace {

using namespace std::chrono_literals;

const std::string kPhantom = std::string(NEEDLELAB_PHANTOM_DIR) + "/prostate.json";

struct Bench {
  Phantom phantom = loadPhantom(kPhantom);
  NeedleModel model{phantom.scene};
  TargetPlan plan = planTarget(model, phantom.targets.front(), 1.0, phantom.planning.entry);
  ControllerSettings settings(const std::string& controller) const {
    return studyControllerSettings(StudySpec{}, controller);
  }
};

/// Runs a program with its standard output into a pipe; returns its output and exit status.
struct Child {
  pid_t pid = -1;
  int out = -1;
};
Child spawn(const std::vector<std::string>& args) {
  int p[2];
  EXPECT_EQ(::pipe2(p, O_CLOEXEC), 0);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, p[1], 1);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  Child c;
  EXPECT_EQ(posix_spawn(&c.pid, argv[0], &fa, nullptr, argv.data(), environ), 0) << argv[0];
  posix_spawn_file_actions_destroy(&fa);
  ::close(p[1]);
  c.out = p[0];
  return c;
}
std::string finish(Child& c, int& status) {
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(c.out, buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  ::close(c.out);
  int w = 0;
  ::waitpid(c.pid, &w, 0);
  status = WIFEXITED(w) ? WEXITSTATUS(w) : -1;
  return text;
}

/// The robot's "tip X Y SLOPE" line.
TipState robotTip(const std::string& out) {
  std::istringstream in(out.substr(out.find("tip ") + 4));
  TipState t;
  in >> t[0] >> t[1] >> t[2];
  return t;
}

TEST(ControlRunSplit, CommandThenObserveIsStep) {
  // step() is command() then observe() of the sensor: with the ideal sensor's measurement
  // given from outside, the whole history is the same, record for record.
  const Bench s;
  for (const char* controller : {"data", "mech", "mpc"}) {
    SCOPED_TRACE(controller);
    ControlRun a(s.model, s.plan, Task::kPathFollowing, s.settings(controller));
    a.runToEnd();
    ControlRun b(s.model, s.plan, Task::kPathFollowing, s.settings(controller));
    b.observeStart({b.plant().tip(), Eigen::Matrix3d::Zero()});
    while (!b.finished()) {
      b.command();
      if (!b.awaitingMeasurement()) break;
      EXPECT_TRUE(b.awaitingMeasurement());
      const TipMeasurement m{b.plant().tip(), Eigen::Matrix3d::Zero()};
      b.observe(&m);
    }
    ASSERT_EQ(a.history().size(), b.history().size());
    EXPECT_GT(a.history().size(), 3u);
    for (std::size_t i = 0; i < a.history().size(); ++i) EXPECT_EQ(a.history()[i], b.history()[i]) << "step " << i;
  }
}

TEST(ControlRunSplit, StoppingFromOutsideEndsTheAwaitedStep) {
  const Bench s;
  ControlRun run(s.model, s.plan, Task::kPointStabilization, s.settings("data"));
  run.step();
  const StepRecord& r = run.command();
  ASSERT_TRUE(run.awaitingMeasurement());
  const Inputs commanded = r.inputs;
  run.stopExternally(StopReason::kSafetyAbort, "link: lost");
  EXPECT_TRUE(run.finished());
  EXPECT_FALSE(run.awaitingMeasurement());
  EXPECT_EQ(run.history().size(), 2u);
  EXPECT_FALSE(run.history().back().measured);
  EXPECT_EQ(run.history().back().stop, StopReason::kSafetyAbort);
  EXPECT_EQ(run.message(), "link: lost");
  EXPECT_EQ(run.plant().inputs(), commanded);
  EXPECT_EQ(run.step().step, 1);  // finished: no more moves
}

/// The loop closed by the robot process, against the same run in process.
void expectNetworkRunEqualsInProcess(const std::string& controller, Task task, bool transform,
                                     double tolerance_mm, const std::string& inputs = "",
                                     double entry_shift_mm = 0.0) {
  const Bench s;
  ControllerSettings settings = s.settings(controller);
  if (!inputs.empty()) settings.inputs = inputs;
  TargetPlan plan = s.plan;
  plan.y_entry_mm += entry_shift_mm;
  ControlRun local(s.model, plan, task, settings);
  local.runToEnd();

  ControlRun served(s.model, plan, task, settings);
  Server server(0);
  std::vector<std::string> args = {NEEDLELAB_TEST_ROBOT, std::to_string(server.port()), kPhantom};
  if (transform) args.push_back("transform");
  Child robot = spawn(args);
  std::optional<Connection> c = server.accept(20s);
  ASSERT_TRUE(c);
  ServeOptions o;
  o.timeout = 20s;
  const ServeOutcome out = loopRun(served, *c, Eigen::Matrix3d::Zero(), o, &server);
  c->close();
  int status = -1;
  const std::string text = finish(robot, status);
  EXPECT_EQ(status, 0) << text;
  EXPECT_TRUE(out.link_ok) << out.reason;

  EXPECT_EQ(served.stopReason(), local.stopReason()) << text;
  ASSERT_EQ(served.history().size(), local.history().size()) << text;
  // The robot's own needle ends where the run in process ends, and as far from the goal.
  const TipState tip = robotTip(text);
  const StepRecord& last = local.history().back();
  EXPECT_LT(std::hypot(tip[0] - last.y_after[0], tip[1] - last.y_after[1]), tolerance_mm) << text;
  const TipState g = local.goal();
  EXPECT_NEAR(std::hypot(tip[0] - g[0], tip[1] - g[1]), last.err_mm, tolerance_mm);
  EXPECT_NE(text.find("commands " + std::to_string(local.history().size() + 1)), std::string::npos) << text;
  const bool bevel = selectsBevel(settings.inputs);
  EXPECT_NE(text.find("bevel_commands " + std::to_string(bevel ? local.history().size() + 1 : 0)),
            std::string::npos) << text;
  if (!transform) {
    for (std::size_t i = 0; i < local.history().size(); ++i) {
      EXPECT_LT((served.history()[i].y_est - local.history()[i].y_est).norm(), 1e-9) << "step " << i;
    }
  }
}

TEST(ServeLoop, OverTcpEqualsTheRunInProcessData) {
  expectNetworkRunEqualsInProcess("data", Task::kPointStabilization, false, 1e-6);
}
TEST(ServeLoop, OverTcpEqualsTheRunInProcessMech) {
  expectNetworkRunEqualsInProcess("mech", Task::kPathFollowing, false, 1e-6);
}
TEST(ServeLoop, OverTcpEqualsTheRunInProcessWithTheBevel) {
  // Entered 0.6 mm low: the target lies toward +y, against the bevel, which must turn.
  expectNetworkRunEqualsInProcess("mech", Task::kPointStabilization, false, 1e-6, "insert,bevel", -0.6);
  const Bench s;
  TargetPlan plan = s.plan;
  plan.y_entry_mm -= 0.6;
  ControllerSettings settings = s.settings("mech");
  settings.inputs = "insert,bevel";
  ControlRun run(s.model, plan, Task::kPointStabilization, settings);
  run.runToEnd();
  EXPECT_EQ(run.stopReason(), StopReason::kGoalReached);
  EXPECT_GT(run.history().back().bevel_flips, 0);  // the test needs a bevel that turned
}
TEST(ServeLoop, ABevelCommandIsAFraction) {
  double f = -1.0;
  std::string why;
  EXPECT_TRUE(bevelFromCommand("0.25", f, why));
  EXPECT_EQ(f, 0.25);
  for (const char* bad : {"1.5", "-0.1", "nan", "0.5 1", "x"}) {
    EXPECT_FALSE(bevelFromCommand(bad, f, why)) << bad;
    EXPECT_NE(why.find("BevelCommand"), std::string::npos);
  }
}
TEST(ServeLoop, TrackerTransformsInFloat32StillReachTheGoal) {
  expectNetworkRunEqualsInProcess("mech", Task::kPointStabilization, true, 1e-3);
}

/// A loop server in a thread, a client in the test, and what the client read at the end.
struct LoopHarness {
  Bench s;
  ControlRun run{s.model, s.plan, Task::kPointStabilization, s.settings("data")};
  Server server{0};
  ServeOutcome outcome;
  std::future<void> done;
  Connection client;

  explicit LoopHarness(std::chrono::milliseconds timeout = 2s) {
    done = std::async(std::launch::async, [this, timeout] {
      std::optional<Connection> c = server.accept(10s);
      if (!c) return;
      ServeOptions o;
      o.timeout = timeout;
      outcome = loopRun(run, *c, Eigen::Matrix3d::Zero(), o, &server);
    });
    std::string why;
    std::optional<Connection> c = connectLoopback(server.port(), 2s, why);
    EXPECT_TRUE(c) << why;
    if (c) client = std::move(*c);
    // The start command: BaseCommand, TemplateCommand, Command.
    for (const char* name : {kBaseCommand, kTemplateCommand, kCommand}) {
      Message m;
      EXPECT_EQ(client.receive(m, 5s, {}, why), Received::kOk) << why;
      EXPECT_EQ(m.device, name);
    }
  }
  /// Everything until the server closes; the last STATUS.
  Status finalStatus(std::vector<Message>* seen = nullptr) {
    Status last;
    Message m;
    std::string why;
    while (client.receive(m, 10s, {}, why) == Received::kOk) {
      if (m.type == "STATUS") {
        EXPECT_TRUE(unpackStatus(m, last, why)) << why;
      }
      if (seen) seen->push_back(m);
    }
    return last;
  }
  void join() { EXPECT_EQ(done.wait_for(20s), std::future_status::ready) << "the server hangs"; }
  void expectStoppedFor(const std::string& reason) {
    join();
    EXPECT_FALSE(outcome.link_ok);
    EXPECT_NE(outcome.reason.find(reason), std::string::npos) << outcome.reason;
    EXPECT_TRUE(run.finished());
    EXPECT_EQ(run.stopReason(), StopReason::kSafetyAbort);
    EXPECT_NE(run.message().find(reason), std::string::npos) << run.message();
  }
};

void sendRaw(Connection& c, const Bytes& b, std::size_t n) {
  std::string why;
  ASSERT_TRUE(c.sendRaw(b.data(), n, 1s, why)) << why;
}

TEST(ServeLoopHostile, WrongDeviceType) {
  LoopHarness h;
  Bytes b = packTransform(kTipMeasured, identity());
  const char image[12] = "IMAGE";
  std::copy(image, image + 12, b.begin() + 2);
  sendRaw(h.client, b, b.size());
  const Status s = h.finalStatus();
  EXPECT_EQ(s.code, kStatusUnknownInstruction);
  EXPECT_NE(s.text.find("IMAGE"), std::string::npos) << s.text;
  h.expectStoppedFor("a IMAGE message 'TipMeasured' (accepted: TRANSFORM, STRING, STATUS)");
}

TEST(ServeLoopHostile, BodySizeOf4GiB) {
  LoopHarness h;
  Bytes b = packTransform(kTipMeasured, identity());
  std::uint64_t v = 4ULL << 30;
  for (int i = 7; i >= 0; --i, v >>= 8) b[42 + i] = static_cast<std::uint8_t>(v & 0xff);
  sendRaw(h.client, b, kHeaderBytes);
  const Status s = h.finalStatus();
  EXPECT_NE(s.text.find("4294967296 bytes"), std::string::npos) << s.text;
  h.expectStoppedFor("4294967296 bytes");
}

TEST(ServeLoopHostile, BadCrc) {
  LoopHarness h;
  Bytes b = packTransform(kTipMeasured, tipPose(h.run.plant().tip()));
  b[kHeaderBytes + 40] ^= 0x01;
  sendRaw(h.client, b, b.size());
  const Status s = h.finalStatus();
  EXPECT_EQ(s.code, kStatusChecksumError);
  h.expectStoppedFor("bad CRC");
}

TEST(ServeLoopHostile, DisconnectInTheMiddleOfAMessage) {
  LoopHarness h;
  const Bytes b = packTransform(kTipMeasured, tipPose(h.run.plant().tip()));
  sendRaw(h.client, b, kHeaderBytes + 20);
  h.client.close();
  h.expectStoppedFor("closed the connection in the body (20 of 48 bytes)");
}

TEST(ServeLoopHostile, NoMeasurementTimesOutAndHoldsTheLastCommand) {
  LoopHarness h(500ms);
  std::vector<Message> seen;
  const auto t0 = std::chrono::steady_clock::now();
  const Status s = h.finalStatus(&seen);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  EXPECT_EQ(s.code, kStatusTimeOut);
  EXPECT_EQ(s.text, "no TipMeasured within 0.5 s");
  // The held command is the last one sent: the start.
  ASSERT_GE(seen.size(), 3u);
  std::string text, why;
  ASSERT_EQ(seen[2].device, kCommand);
  ASSERT_TRUE(unpackString(seen[2], text, why));
  Inputs held;
  ASSERT_TRUE(inputsFromCommand(text, held, why));
  EXPECT_EQ(held, h.run.initialInputs());
  h.expectStoppedFor("no TipMeasured within 0.5 s");
  EXPECT_TRUE(h.run.history().empty());
}

TEST(ServeLoopHostile, OutOfRangeMeasurement) {
  LoopHarness h;
  TipState far = h.run.plant().tip();
  far[1] += 35.0;
  std::string why;
  ASSERT_TRUE(h.client.send(packTransform(kTipMeasured, tipPose(far)), 1s, why));
  const Status s = h.finalStatus();
  EXPECT_EQ(s.code, kStatusOverflow);
  h.expectStoppedFor("out of range");
}

TEST(ServeLoopHostile, AClientsErrorStatusStopsTheRun) {
  LoopHarness h;
  std::string why;
  // An OK status is only news; a robot's emergency stop ends the run.
  ASSERT_TRUE(h.client.send(packStatus("Robot", {kStatusOk, "", "moving"}), 1s, why));
  ASSERT_TRUE(h.client.send(packStatus("Robot", {18, "E_STOP", "emergency stop pressed"}), 1s, why));
  const Status s = h.finalStatus();
  EXPECT_EQ(s.code, 18);
  h.expectStoppedFor("the client reported: E_STOP emergency stop pressed");
}

TEST(ServeLoopHostile, SecondClientIsRefusedAndTheFirstUnaffected) {
  const Bench s;
  ControlRun local(s.model, s.plan, Task::kPointStabilization, s.settings("data"));
  local.runToEnd();

  LoopHarness h;  // it read the start command; this client is the robot from here
  Plant robot_needle(s.model);
  robot_needle.reset(h.run.initialInputs()[1]);
  auto measured = [&] {
    const TipState t = robot_needle.tip();
    return packString(kTipMeasured, shortestDecimal(t[0]) + " " + shortestDecimal(t[1]) + " " +
                                        shortestDecimal(t[2]));
  };
  std::string why;
  ASSERT_TRUE(h.client.send(measured(), 1s, why)) << why;
  Status busy;
  bool refused = false;
  test::RobotResult r;
  int commands = 0;
  while (true) {
    Message m;
    if (h.client.receive(m, 10s, {}, why) != Received::kOk) break;
    if (m.type == "STATUS") {
      ASSERT_TRUE(unpackStatus(m, r.status, why));
      r.got_status = true;
      break;
    }
    if (m.device != kCommand) continue;
    std::string text;
    Inputs u;
    ASSERT_TRUE(unpackString(m, text, why) && inputsFromCommand(text, u, why)) << why;
    ASSERT_TRUE(robot_needle.moveTo(u).converged);
    ++commands;
    ASSERT_TRUE(h.client.send(measured(), 1s, why)) << why;
    if (commands == 3) {
      // A second client while the first is served: told "busy" and closed.
      std::optional<Connection> second = connectLoopback(h.server.port(), 2s, why);
      ASSERT_TRUE(second) << why;
      Message m2;
      ASSERT_EQ(second->receive(m2, 5s, {}, why), Received::kOk) << why;
      ASSERT_TRUE(unpackStatus(m2, busy, why)) << why;
      refused = true;
      EXPECT_EQ(second->receive(m2, 5s, {}, why), Received::kClosed) << why;
    }
  }
  r.tip = robot_needle.tip();
  h.join();
  EXPECT_TRUE(refused);
  EXPECT_EQ(busy.code, kStatusBusy);
  EXPECT_NE(busy.text.find("busy: serving 127.0.0.1:"), std::string::npos) << busy.text;
  EXPECT_TRUE(h.outcome.link_ok) << h.outcome.reason;
  EXPECT_GE(h.outcome.refused, 1);
  EXPECT_TRUE(r.got_status);
  EXPECT_EQ(h.run.stopReason(), local.stopReason());
  ASSERT_EQ(h.run.history().size(), local.history().size());
  EXPECT_LT((r.tip - local.history().back().y_after).head<2>().norm(), 1e-6);
}

TEST(ServeStream, AClientThatNeverReadsDoesNotBlockTheServer) {
  const Bench s;
  ControlRun run(s.model, s.plan, Task::kPathFollowing, s.settings("mech"));
  Server server(0);
  ServeOutcome outcome;
  std::future<void> done = std::async(std::launch::async, [&] {
    std::optional<Connection> c = server.accept(10s);
    if (!c) return;
    c->setSendBuffer(4096);
    ServeOptions o;
    o.timeout = 300ms;
    outcome = streamRun(run, *c, {}, o, &server);
  });
  // A client with a small receive window that reads nothing.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 2048;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(done.wait_for(30s), std::future_status::ready) << "the server blocked on a client that never reads";
  ::close(fd);
  EXPECT_FALSE(outcome.link_ok);
  EXPECT_NE(outcome.reason.find("does not read"), std::string::npos) << outcome.reason;
  EXPECT_LT(outcome.steps, static_cast<int>(run.settings().max_steps));
}

TEST(ServeStream, SendsEveryStepsDevicesAndTheTargetsOnce) {
  const Bench s;
  ControlRun run(s.model, s.plan, Task::kPointStabilization, s.settings("mech"));
  Server server(0);
  std::future<ServeOutcome> done = std::async(std::launch::async, [&] {
    std::optional<Connection> c = server.accept(10s);
    std::vector<NamedPoint> targets = {{"Target 1", "Targets", {s.plan.goal[0], s.plan.goal[1], 0}, 1}};
    return c ? streamRun(run, *c, targets, ServeOptions{}, &server) : ServeOutcome{false, "no client"};
  });
  std::string why;
  std::optional<Connection> c = connectLoopback(server.port(), 2s, why);
  ASSERT_TRUE(c) << why;
  std::map<std::string, int> count;
  Message m, last_tip;
  std::string last_status;
  while (c->receive(m, 10s, {1 << 20, {}}, why) == Received::kOk) {
    ++count[m.type + " " + m.device];
    if (m.device == kNeedleTip) last_tip = m;
    if (m.type == "STRING") {
      ASSERT_TRUE(unpackString(m, last_status, why));
    }
  }
  const ServeOutcome out = done.get();
  EXPECT_TRUE(out.link_ok) << out.reason;
  const int frames = static_cast<int>(run.history().size()) + 1;  // the start and every step
  EXPECT_EQ(count["POINT Targets"], 1);
  EXPECT_EQ(count["TRANSFORM NeedleTip"], frames);
  EXPECT_EQ(count["TRANSFORM NeedleBase"], frames);
  EXPECT_EQ(count["TRANSFORM Template"], frames);
  EXPECT_EQ(count["POLYDATA NeedleShape"], frames);
  EXPECT_EQ(count["STRING Status"], frames);
  EXPECT_EQ(count["STATUS Status"], 1);
  // The last NeedleTip is the run's last tip, rotated by atan(slope).
  Matrix4 tip;
  ASSERT_TRUE(unpackTransform(last_tip, tip, why)) << why;
  const TipState y = run.plant().tip();
  EXPECT_NEAR(tip[0][3], y[0], 1e-4);
  EXPECT_NEAR(tip[1][3], y[1], 1e-4);
  EXPECT_NEAR(std::atan2(tip[1][0], tip[0][0]), std::atan(y[2]), 1e-6);
  EXPECT_NE(last_status.find("state=finished stop=" + std::string(stopReasonName(run.stopReason()))),
            std::string::npos)
      << last_status;
}

}  // namespace
}  // namespace needlelab::igtlink
