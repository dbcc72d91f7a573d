// The window's OpenIGTLink stream (core/igtl/streamer.h): frames published from one thread
// reach a client from the streamer's own; a second client is refused; one that never reads
// is dropped, and publishing never waits on the network.

#include <chrono>
#include <gtest/gtest.h>
#include <thread>

#include "igtl/streamer.h"

namespace needlelab::igtlink {
namespace {

using namespace std::chrono_literals;

/// Waits up to 5 s for `ok` on the streamer's state.
template <class F>
bool waitFor(const FrameStreamer& s, F ok) {
  for (int i = 0; i < 500; ++i) {
    if (ok(s.state())) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

TEST(FrameStreamer, SendsTheOnceMessagesThenTheNewestFrame) {
  FrameStreamer s;
  s.start(0);
  ASSERT_TRUE(s.state().listening);
  ASSERT_GT(s.state().port, 0);
  s.publishOnce({packPoints("Targets", {{"Target 1", "Targets", {40, -2, 0}, 1}})});
  s.publish({packTransform("NeedleTip", planarPose(1, 2, 0, 0))});
  std::string why;
  std::optional<Connection> c = connectLoopback(s.state().port, 2s, why);
  ASSERT_TRUE(c) << why;
  ASSERT_TRUE(waitFor(s, [](const FrameStreamer::State& st) { return !st.client.empty(); }));
  Message m;
  ASSERT_EQ(c->receive(m, 5s, {}, why), Received::kOk) << why;
  EXPECT_EQ(m.device, "Targets");
  ASSERT_EQ(c->receive(m, 5s, {}, why), Received::kOk) << why;
  EXPECT_EQ(m.device, "NeedleTip");
  s.publish({packTransform("NeedleTip", planarPose(3, 4, 0, 0))});
  ASSERT_EQ(c->receive(m, 5s, {}, why), Received::kOk) << why;
  Matrix4 t;
  ASSERT_TRUE(unpackTransform(m, t, why));
  EXPECT_NEAR(t[0][3], 3.0, 1e-6);

  // A second client while one is served: told busy, closed; the first still gets frames.
  std::optional<Connection> second = connectLoopback(s.state().port, 2s, why);
  ASSERT_TRUE(second) << why;
  ASSERT_EQ(second->receive(m, 5s, {}, why), Received::kOk) << why;
  Status busy;
  ASSERT_TRUE(unpackStatus(m, busy, why));
  EXPECT_EQ(busy.code, kStatusBusy);
  s.publish({packTransform("NeedleTip", planarPose(5, 6, 0, 0))});
  ASSERT_EQ(c->receive(m, 5s, {}, why), Received::kOk) << why;
  ASSERT_TRUE(unpackTransform(m, t, why));
  EXPECT_NEAR(t[0][3], 5.0, 1e-6);

  // The client leaves: the streamer notices and waits for the next.
  c->close();
  s.publish({packTransform("NeedleTip", planarPose(7, 8, 0, 0))});
  EXPECT_TRUE(waitFor(s, [](const FrameStreamer::State& st) { return st.client.empty(); }));
  s.stop();
  EXPECT_FALSE(s.state().listening);
  EXPECT_FALSE(connectLoopback(s.state().port, 500ms, why));
}

TEST(FrameStreamer, AClientThatNeverReadsIsDroppedAndPublishingNeverWaits) {
  FrameStreamer s;
  s.start(0, 200ms);
  std::string why;
  std::optional<Connection> c = connectLoopback(s.state().port, 2s, why);
  ASSERT_TRUE(c) << why;
  ASSERT_TRUE(waitFor(s, [](const FrameStreamer::State& st) { return !st.client.empty(); }));
  const Bytes big(1 << 20, 0x42);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 200 && s.state().error.empty(); ++i) {
    const auto p0 = std::chrono::steady_clock::now();
    s.publish({big});
    EXPECT_LT(std::chrono::steady_clock::now() - p0, 100ms) << "publish waited on the network";
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_TRUE(waitFor(s, [](const FrameStreamer::State& st) { return !st.error.empty(); }));
  EXPECT_NE(s.state().error.find("does not read"), std::string::npos) << s.state().error;
  EXPECT_TRUE(s.state().client.empty());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 20s);
}

}  // namespace
}  // namespace needlelab::igtlink
