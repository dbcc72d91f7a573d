// The OpenIGTLink messages and the strict receiver (core/igtl/igtl_link.h), over real TCP
// connections on 127.0.0.1 (ephemeral ports, so that tests run in parallel).

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <gtest/gtest.h>
#include <thread>

#include "igtl/igtl_link.h"

namespace needlelab::igtlink {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// A connected pair: the server's side and the client's.
struct Pair {
  Server server{0};
  Connection client, served;
  Pair() {
    std::string why;
    std::optional<Connection> c = connectLoopback(server.port(), 2s, why);
    EXPECT_TRUE(c) << why;
    if (c) client = std::move(*c);
    std::optional<Connection> s = server.accept(2s);
    EXPECT_TRUE(s);
    if (s) served = std::move(*s);
  }
};

Received receiveOn(Connection& c, Message& m, std::string& why, ReceiveLimits limits = {},
                   std::chrono::milliseconds timeout = 2s) {
  return c.receive(m, timeout, limits, why);
}

void sendBytes(Connection& c, const Bytes& b, std::size_t n) {
  std::string why;
  ASSERT_TRUE(c.sendRaw(b.data(), n, 1s, why)) << why;
}

/// Writes a big-endian 64-bit value into the header at `offset`.
void put64(Bytes& b, std::size_t offset, std::uint64_t v) {
  for (int i = 7; i >= 0; --i, v >>= 8) b[offset + i] = static_cast<std::uint8_t>(v & 0xff);
}
constexpr std::size_t kTypeOffset = 2, kBodySizeOffset = 2 + 12 + 20 + 8;

TEST(IgtlLink, MessagesRoundTripThroughTheLibrary) {
  Pair p;
  const Matrix4 pose = planarPose(42.5, -3.25, 0.0, 0.1);
  std::string why;
  ASSERT_TRUE(p.served.send(packTransform("NeedleTip", pose), 1s, why)) << why;
  ASSERT_TRUE(p.served.send(packString("Status", "step=3 state=running"), 1s, why));
  ASSERT_TRUE(p.served.send(packStatus("Status", {kStatusTimeOut, "TIME_OUT", "no TipMeasured"}), 1s, why));
  ASSERT_TRUE(p.served.send(packPoints("Targets", {{"Target 1", "Targets", {40.2, -1.8, 0}, 1.0},
                                                   {"Target 2", "Targets", {54.6, -3.1, 0}, 2.0}}),
                            1s, why));
  ASSERT_TRUE(p.served.send(packPolyLine("NeedleShape", {{-100, 0, 0}, {0, 0.5, 0}, {42, -3, 0}}), 1s, why));

  Message m;
  ASSERT_EQ(receiveOn(p.client, m, why), Received::kOk) << why;
  EXPECT_EQ(m.type, "TRANSFORM");
  EXPECT_EQ(m.device, "NeedleTip");
  Matrix4 back;
  ASSERT_TRUE(unpackTransform(m, back, why)) << why;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(back[i][j], pose[i][j], 1e-5) << i << ',' << j;
  }
  ASSERT_EQ(receiveOn(p.client, m, why), Received::kOk) << why;
  std::string text;
  ASSERT_TRUE(unpackString(m, text, why)) << why;
  EXPECT_EQ(text, "step=3 state=running");
  ASSERT_EQ(receiveOn(p.client, m, why), Received::kOk) << why;
  Status s;
  ASSERT_TRUE(unpackStatus(m, s, why)) << why;
  EXPECT_EQ(s.code, kStatusTimeOut);
  EXPECT_EQ(s.error_name, "TIME_OUT");
  EXPECT_EQ(s.text, "no TipMeasured");
  ASSERT_EQ(receiveOn(p.client, m, why), Received::kOk) << why;
  std::vector<NamedPoint> points;
  ASSERT_TRUE(unpackPoints(m, points, why)) << why;
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].name, "Target 2");
  EXPECT_NEAR(points[1].position.x, 54.6, 1e-5);
  EXPECT_NEAR(points[1].radius, 2.0, 1e-6);
  ASSERT_EQ(receiveOn(p.client, m, why), Received::kOk) << why;
  std::vector<Point3> line;
  ASSERT_TRUE(unpackPolyLine(m, line, why)) << why;
  ASSERT_EQ(line.size(), 3u);
  EXPECT_NEAR(line[2].y, -3.0, 1e-6);
  // A message of another type is not read as this one.
  EXPECT_FALSE(unpackTransform(m, back, why));
}

TEST(IgtlLink, ServerListensOnLoopbackOnly) {
  Server server(0);
  ASSERT_GT(server.port(), 0);
  // 127.0.0.2 is the loopback interface too, but not the address the server bound.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  ::inet_pton(AF_INET, "127.0.0.2", &a.sin_addr);
  EXPECT_NE(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  EXPECT_EQ(errno, ECONNREFUSED);
  ::close(fd);
  std::string why;
  EXPECT_TRUE(connectLoopback(server.port(), 1s, why)) << why;
  // A port in use is refused naming it.
  try {
    Server again(server.port());
    FAIL() << "a second server on the same port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(server.port())), std::string::npos) << e.what();
  }
}

TEST(IgtlLink, RefusesAMessageTypeNotAccepted) {
  Pair p;
  Bytes b = packString("TipMeasured", "1 2 3");
  std::string why;
  ASSERT_TRUE(p.client.send(b, 1s, why));
  Message m;
  EXPECT_EQ(receiveOn(p.served, m, why, {kDefaultMaxBody, {"TRANSFORM"}}), Received::kMalformed);
  EXPECT_NE(why.find("a STRING message 'TipMeasured' (accepted: TRANSFORM)"), std::string::npos) << why;
  // A type that is not text at all.
  Pair q;
  b = packTransform("TipMeasured", identity());
  b[kTypeOffset] = 0x01;
  sendBytes(q.client, b, b.size());
  EXPECT_EQ(receiveOn(q.served, m, why), Received::kMalformed);
  EXPECT_NE(why.find("not printable"), std::string::npos) << why;
}

TEST(IgtlLink, RefusesA4GiBBodyBeforeReadingOrAllocatingIt) {
  Pair p;
  Bytes b = packTransform("TipMeasured", identity());
  put64(b, kBodySizeOffset, 4ULL << 30);
  sendBytes(p.client, b, kHeaderBytes);  // the header alone: nothing more is waited for
  Message m;
  std::string why;
  const auto t0 = Clock::now();
  EXPECT_EQ(receiveOn(p.served, m, why), Received::kMalformed);
  EXPECT_LT(Clock::now() - t0, 1s);
  EXPECT_NE(why.find("a body of 4294967296 bytes (at most 65536)"), std::string::npos) << why;
}

TEST(IgtlLink, RefusesABadCrc) {
  Pair p;
  Bytes b = packTransform("TipMeasured", planarPose(1, 2, 0, 0));
  b.back() ^= 0x40;
  sendBytes(p.client, b, b.size());
  Message m;
  std::string why;
  EXPECT_EQ(receiveOn(p.served, m, why), Received::kMalformed);
  EXPECT_NE(why.find("bad CRC"), std::string::npos) << why;
}

TEST(IgtlLink, RefusesAnotherHeaderVersion) {
  Pair p;
  Bytes b = packTransform("TipMeasured", identity());
  b[1] = 2;  // version 2 (protocol 3's header)
  sendBytes(p.client, b, b.size());
  Message m;
  std::string why;
  EXPECT_EQ(receiveOn(p.served, m, why), Received::kMalformed);
  EXPECT_NE(why.find("header version 2"), std::string::npos) << why;
}

TEST(IgtlLink, ADisconnectInTheMiddleOfAMessageIsClosedNotAMessage) {
  const Bytes b = packTransform("TipMeasured", identity());
  std::string why;
  Message m;
  {
    Pair p;
    sendBytes(p.client, b, 30);
    p.client.close();
    EXPECT_EQ(receiveOn(p.served, m, why), Received::kClosed);
    EXPECT_NE(why.find("in a header (30 of 58 bytes)"), std::string::npos) << why;
  }
  {
    Pair p;
    sendBytes(p.client, b, kHeaderBytes + 10);
    p.client.close();
    EXPECT_EQ(receiveOn(p.served, m, why), Received::kClosed);
    EXPECT_NE(why.find("in the body (10 of 48 bytes)"), std::string::npos) << why;
  }
  {
    Pair p;
    p.client.close();
    EXPECT_EQ(receiveOn(p.served, m, why), Received::kClosed);
    EXPECT_EQ(why, "the peer closed the connection");
  }
}

TEST(IgtlLink, SilenceAndATruncatedMessageTimeOut) {
  Pair p;
  Message m;
  std::string why;
  auto t0 = Clock::now();
  EXPECT_EQ(receiveOn(p.served, m, why, {}, 200ms), Received::kTimeout);
  EXPECT_GE(Clock::now() - t0, 190ms);
  EXPECT_LT(Clock::now() - t0, 2s);
  EXPECT_EQ(why, "no message within 200 ms");
  const Bytes b = packTransform("TipMeasured", identity());
  sendBytes(p.client, b, kHeaderBytes + 20);
  t0 = Clock::now();
  EXPECT_EQ(receiveOn(p.served, m, why, {}, 200ms), Received::kTimeout);
  EXPECT_LT(Clock::now() - t0, 2s);
  EXPECT_NE(why.find("a body cut short (20 of 48 bytes)"), std::string::npos) << why;
}

TEST(IgtlLink, SendingToAClientThatNeverReadsTimesOut) {
  Pair p;
  p.served.setSendBuffer(4096);
  const Bytes chunk(256 * 1024, 0x55);
  std::string why;
  const auto t0 = Clock::now();
  bool failed = false;
  for (int i = 0; i < 64 && !failed; ++i) failed = !p.served.send(chunk, 300ms, why);
  EXPECT_TRUE(failed) << "16 MiB went to a client that reads nothing";
  EXPECT_LT(Clock::now() - t0, 5s);
  EXPECT_NE(why.find("the peer does not read"), std::string::npos) << why;
}

TEST(IgtlLink, StringsAreReadStrictly) {
  Message m;
  m.type = "STRING";
  m.device = "TipMeasured";
  m.packed = packString("TipMeasured", "1 2 3");
  std::string text, why;
  ASSERT_TRUE(unpackString(m, text, why)) << why;
  EXPECT_EQ(text, "1 2 3");
  m.packed[kHeaderBytes + 3] = 9;  // a length longer than the body
  EXPECT_FALSE(unpackString(m, text, why));
  EXPECT_NE(why.find("length does not match"), std::string::npos) << why;
  m.packed = packString("TipMeasured", "1 2 3");
  m.packed[kHeaderBytes + 1] = 7;  // encoding 7
  EXPECT_FALSE(unpackString(m, text, why));
  EXPECT_NE(why.find("encoding 7"), std::string::npos) << why;
}

}  // namespace
}  // namespace needlelab::igtlink
