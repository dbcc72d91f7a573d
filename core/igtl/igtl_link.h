#pragma once

// OpenIGTLink (protocol version 2, header version 1) over TCP on the loopback interface:
// the messages NeedleLab sends and reads, and a strict receiver. The messages are packed and
// unpacked by the Debian library (libopenigtlink); its headers stay in igtl_link.cpp. The
// sockets are NeedleLab's own, so that the server binds 127.0.0.1 only and every receive and
// send has a deadline.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace needlelab::igtlink {

/// 3D Slicer's default OpenIGTLink port.
inline constexpr int kDefaultPort = 18944;
/// The largest message body accepted by default (a TRANSFORM is 48 bytes, a STRING command a
/// few dozen): a header announcing more is refused before anything is allocated.
inline constexpr std::uint64_t kDefaultMaxBody = 64 * 1024;
/// The header's size on the wire.
inline constexpr std::size_t kHeaderBytes = 58;

/// A 4×4 homogeneous transform, row-major ([row][column]); translation in the last column, mm.
using Matrix4 = std::array<std::array<double, 4>, 4>;
[[nodiscard]] Matrix4 identity();
/// A rotation by `angle_rad` about z and a translation (x, y, z) in mm.
[[nodiscard]] Matrix4 planarPose(double x, double y, double z, double angle_rad);

struct Point3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
/// One element of a POINT message.
struct NamedPoint {
  std::string name, group;
  Point3 position;
  double radius = 0.0;
};
struct Status {
  int code = 1;  ///< OpenIGTLink's status codes: 1 OK, 7 time-out, ...
  std::string error_name;  ///< At most 19 characters on the wire.
  std::string text;
};
/// OpenIGTLink's status codes used here.
inline constexpr int kStatusOk = 1;
inline constexpr int kStatusUnknownError = 2;
inline constexpr int kStatusBusy = 6;
inline constexpr int kStatusTimeOut = 7;
inline constexpr int kStatusOverflow = 8;
inline constexpr int kStatusChecksumError = 9;
inline constexpr int kStatusUnknownInstruction = 12;

/// A packed message: the header followed by the body, as on the wire.
using Bytes = std::vector<std::uint8_t>;

// Packing. Device names are at most 20 characters (longer ones are cut by the protocol).
[[nodiscard]] Bytes packTransform(const std::string& device, const Matrix4& m);
/// A POLYDATA of the points joined, in order, by one polyline.
[[nodiscard]] Bytes packPolyLine(const std::string& device, const std::vector<Point3>& points);
[[nodiscard]] Bytes packPoints(const std::string& device, const std::vector<NamedPoint>& points);
/// A STRING in US-ASCII (MIBenum 3); at most 65535 bytes.
[[nodiscard]] Bytes packString(const std::string& device, const std::string& text);
[[nodiscard]] Bytes packStatus(const std::string& device, const Status& s);

/// A received message whose header was valid and whose body matched its CRC.
struct Message {
  std::string type;    ///< "TRANSFORM"
  std::string device;  ///< "TipMeasured"
  Bytes packed;        ///< Header and body.
};

// Unpacking a received message; false with `why` if its body is not a valid one of the type.
bool unpackTransform(const Message& msg, Matrix4& m, std::string& why);
bool unpackString(const Message& msg, std::string& text, std::string& why);
bool unpackStatus(const Message& msg, Status& s, std::string& why);
bool unpackPoints(const Message& msg, std::vector<NamedPoint>& points, std::string& why);
bool unpackPolyLine(const Message& msg, std::vector<Point3>& points, std::string& why);

/// What a receiver accepts.
struct ReceiveLimits {
  std::uint64_t max_body = kDefaultMaxBody;
  /// The message types accepted ("TRANSFORM", ...); empty: any.
  std::vector<std::string> types;
};

enum class Received { kOk, kTimeout, kClosed, kMalformed };

/// One TCP connection (moved, not copied); closed by the destructor.
class Connection {
 public:
  Connection() = default;
  explicit Connection(int fd, std::string peer);
  ~Connection();
  Connection(Connection&& o) noexcept;
  Connection& operator=(Connection&& o) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  [[nodiscard]] bool open() const { return fd_ >= 0; }
  /// "127.0.0.1:54321".
  [[nodiscard]] const std::string& peer() const { return peer_; }
  void close();
  /// Caps the kernel's send buffer (bytes): how much a client that does not read can hold
  /// before send() waits (and times out).
  void setSendBuffer(int bytes);

  /// Waits up to `wait` for something to read (or the peer's end); true if there is.
  [[nodiscard]] bool readable(std::chrono::milliseconds wait) const;
  /// Reads one whole message within `timeout`: the header (version 1, a type of `limits`,
  /// a body no larger than limits.max_body), then the body, whose CRC-64 must match. A bad
  /// message is kMalformed with `why`; the connection is then out of step and should be
  /// closed. kClosed: the peer closed (also in the middle of a message); kTimeout: nothing
  /// whole within the time.
  Received receive(Message& msg, std::chrono::milliseconds timeout, const ReceiveLimits& limits,
                   std::string& why);
  /// Writes all of `bytes` within `timeout` (a peer that does not read fills the socket's
  /// buffer and makes this fail, not block); false with `why`.
  bool send(const Bytes& bytes, std::chrono::milliseconds timeout, std::string& why);
  /// Writes raw bytes (for tests of hostile peers); as send().
  bool sendRaw(const std::uint8_t* data, std::size_t n, std::chrono::milliseconds timeout,
               std::string& why);

 private:
  /// Reads exactly n bytes by `deadline`; kOk, kClosed or kTimeout, with how many came.
  Received readExactly(std::uint8_t* data, std::size_t n,
                       std::chrono::steady_clock::time_point deadline, std::size_t& got);
  int fd_ = -1;
  std::string peer_;
};

/// A TCP server listening on 127.0.0.1 only.
class Server {
 public:
  /// Port 0: any free port (see port()). Throws std::runtime_error naming the port if it
  /// cannot listen (in use, no permission).
  explicit Server(int port);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  [[nodiscard]] int port() const { return port_; }
  /// The next client within `timeout`, or nothing.
  std::optional<Connection> accept(std::chrono::milliseconds timeout);
  /// Accepts every client waiting now, sends it a STATUS `device` "busy" with `why`, and
  /// closes it (one client at a time); returns how many.
  int refuseWaiting(const std::string& device, const std::string& why);

 private:
  int fd_ = -1;
  int port_ = 0;
};

/// A client connection to 127.0.0.1:port within `timeout`; nothing, with `why`, if refused.
std::optional<Connection> connectLoopback(int port, std::chrono::milliseconds timeout,
                                          std::string& why);

}  // namespace needlelab::igtlink
