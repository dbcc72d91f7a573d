#include "igtl/igtl_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <list>
#include <stdexcept>

#include <igtlMessageHeader.h>
#include <igtlPointMessage.h>
#include <igtlPolyDataMessage.h>
#include <igtlStatusMessage.h>
#include <igtlStringMessage.h>
#include <igtlTimeStamp.h>
#include <igtlTransformMessage.h>
#include <igtl_header.h>
#include <igtl_util.h>

namespace needlelab::igtlink {

namespace {

using Clock = std::chrono::steady_clock;

static_assert(sizeof(igtl_header) == kHeaderBytes);

template <class M>
Bytes packed(M& m) {
  igtl::TimeStamp::Pointer now = igtl::TimeStamp::New();
  now->GetTime();
  m.SetTimeStamp(now);
  m.Pack();
  const auto* p = static_cast<const std::uint8_t*>(m.GetPackPointer());
  return Bytes(p, p + m.GetPackSize());
}

/// The message's body through the library's class M, CRC checked again; nullptr with `why`.
template <class M>
typename M::Pointer unpacked(const Message& msg, const char* type, std::string& why) {
  if (msg.type != type) {
    why = "a " + msg.type + " message where a " + type + " was expected";
    return nullptr;
  }
  if (msg.packed.size() < kHeaderBytes) {
    why = "a message shorter than its header";
    return nullptr;
  }
  igtl::MessageHeader::Pointer h = igtl::MessageHeader::New();
  h->InitPack();
  std::memcpy(h->GetPackPointer(), msg.packed.data(), kHeaderBytes);
  h->Unpack();
  typename M::Pointer m = M::New();
  m->SetMessageHeader(h);
  m->AllocatePack();
  const std::size_t body = msg.packed.size() - kHeaderBytes;
  if (static_cast<std::size_t>(m->GetPackBodySize()) != body) {
    why = std::string(type) + ": the header's body size does not match the body";
    return nullptr;
  }
  std::memcpy(m->GetPackBodyPointer(), msg.packed.data() + kHeaderBytes, body);
  if (!(m->Unpack(1) & igtl::MessageHeader::UNPACK_BODY)) {
    why = std::string(type) + " '" + msg.device + "': the body is not valid (CRC or layout)";
    return nullptr;
  }
  return m;
}

std::string errnoText(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

bool setNonBlocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  return flags >= 0 && fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

/// Milliseconds left until `deadline` (0 if past), for poll().
int msLeft(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::clamp<long long>(left.count(), 0, 1 << 30));
}

std::string peerOf(const sockaddr_in& a) {
  char host[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, host, sizeof host);
  return std::string(host) + ":" + std::to_string(ntohs(a.sin_port));
}

/// The printable text of a fixed-size, NUL-padded header field; false if it has other bytes.
bool headerText(const char* field, std::size_t n, std::string& out) {
  out.clear();
  std::size_t i = 0;
  for (; i < n && field[i] != '\0'; ++i) {
    const auto c = static_cast<unsigned char>(field[i]);
    if (c < 0x20 || c > 0x7e) return false;
    out.push_back(field[i]);
  }
  return true;
}

std::uint16_t be16(const std::uint8_t* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }

}  // namespace

Matrix4 identity() {
  Matrix4 m{};
  for (int i = 0; i < 4; ++i) m[i][i] = 1.0;
  return m;
}

Matrix4 planarPose(double x, double y, double z, double angle_rad) {
  Matrix4 m = identity();
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  m[0][0] = c;
  m[0][1] = -s;
  m[1][0] = s;
  m[1][1] = c;
  m[0][3] = x;
  m[1][3] = y;
  m[2][3] = z;
  return m;
}

Bytes packTransform(const std::string& device, const Matrix4& m) {
  igtl::TransformMessage::Pointer msg = igtl::TransformMessage::New();
  msg->SetDeviceName(device.c_str());
  igtl::Matrix4x4 f;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) f[i][j] = static_cast<float>(m[i][j]);
  }
  msg->SetMatrix(f);
  return packed(*msg);
}

Bytes packPolyLine(const std::string& device, const std::vector<Point3>& points) {
  igtl::PolyDataMessage::Pointer msg = igtl::PolyDataMessage::New();
  msg->SetDeviceName(device.c_str());
  igtl::PolyDataPointArray::Pointer pts = igtl::PolyDataPointArray::New();
  std::list<igtlUint32> line;
  for (std::size_t i = 0; i < points.size(); ++i) {
    pts->AddPoint(static_cast<igtlFloat32>(points[i].x), static_cast<igtlFloat32>(points[i].y),
                  static_cast<igtlFloat32>(points[i].z));
    line.push_back(static_cast<igtlUint32>(i));
  }
  msg->SetPoints(pts);
  if (points.size() >= 2) {
    igtl::PolyDataCellArray::Pointer lines = igtl::PolyDataCellArray::New();
    lines->AddCell(line);
    msg->SetLines(lines);
  }
  return packed(*msg);
}

Bytes packPoints(const std::string& device, const std::vector<NamedPoint>& points) {
  igtl::PointMessage::Pointer msg = igtl::PointMessage::New();
  msg->SetDeviceName(device.c_str());
  for (const NamedPoint& p : points) {
    igtl::PointElement::Pointer e = igtl::PointElement::New();
    e->SetName(p.name.c_str());
    e->SetGroupName(p.group.c_str());
    e->SetRGBA(255, 64, 64, 255);
    e->SetPosition(static_cast<igtlFloat32>(p.position.x), static_cast<igtlFloat32>(p.position.y),
                   static_cast<igtlFloat32>(p.position.z));
    e->SetRadius(static_cast<igtlFloat32>(p.radius));
    msg->AddPointElement(e);
  }
  return packed(*msg);
}

Bytes packString(const std::string& device, const std::string& text) {
  if (text.size() > 0xffff) throw std::invalid_argument("STRING " + device + ": longer than 65535 bytes");
  igtl::StringMessage::Pointer msg = igtl::StringMessage::New();
  msg->SetDeviceName(device.c_str());
  msg->SetEncoding(3);  // US-ASCII
  msg->SetString(text.c_str());
  return packed(*msg);
}

Bytes packStatus(const std::string& device, const Status& s) {
  igtl::StatusMessage::Pointer msg = igtl::StatusMessage::New();
  msg->SetDeviceName(device.c_str());
  msg->SetCode(s.code);
  msg->SetSubCode(0);
  msg->SetErrorName(s.error_name.substr(0, 19).c_str());
  msg->SetStatusString(s.text.c_str());
  return packed(*msg);
}

bool unpackTransform(const Message& msg, Matrix4& m, std::string& why) {
  // 12 float32: the rotation's columns, then the translation (the protocol's layout).
  if (msg.packed.size() != kHeaderBytes + 48) {
    why = "TRANSFORM '" + msg.device + "': a body of " +
          std::to_string(msg.packed.size() - std::min(msg.packed.size(), kHeaderBytes)) +
          " bytes (48 expected)";
    return false;
  }
  const igtl::TransformMessage::Pointer t = unpacked<igtl::TransformMessage>(msg, "TRANSFORM", why);
  if (!t) return false;
  igtl::Matrix4x4 f;
  t->GetMatrix(f);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (!std::isfinite(f[i][j])) {
        why = "TRANSFORM '" + msg.device + "': a value that is not a finite number";
        return false;
      }
      m[i][j] = f[i][j];
    }
  }
  return true;
}

bool unpackString(const Message& msg, std::string& text, std::string& why) {
  // Read here, strictly: the encoding, the length, and exactly that many bytes.
  if (msg.type != "STRING") {
    why = "a " + msg.type + " message where a STRING was expected";
    return false;
  }
  const std::size_t body = msg.packed.size() - std::min(msg.packed.size(), kHeaderBytes);
  const std::uint8_t* p = msg.packed.data() + kHeaderBytes;
  if (body < 4 || 4 + static_cast<std::size_t>(be16(p + 2)) != body) {
    why = "STRING '" + msg.device + "': its length does not match its body";
    return false;
  }
  const std::uint16_t encoding = be16(p);
  if (encoding != 3 && encoding != 106) {  // US-ASCII, UTF-8
    why = "STRING '" + msg.device + "': encoding " + std::to_string(encoding) +
          " (US-ASCII 3 or UTF-8 106 expected)";
    return false;
  }
  text.assign(reinterpret_cast<const char*>(p + 4), body - 4);
  if (text.find('\0') != std::string::npos) {
    why = "STRING '" + msg.device + "': a NUL byte in the text";
    return false;
  }
  return true;
}

bool unpackStatus(const Message& msg, Status& s, std::string& why) {
  const igtl::StatusMessage::Pointer m = unpacked<igtl::StatusMessage>(msg, "STATUS", why);
  if (!m) return false;
  s.code = m->GetCode();
  s.error_name = m->GetErrorName();
  s.text = m->GetStatusString();
  return true;
}

bool unpackPoints(const Message& msg, std::vector<NamedPoint>& points, std::string& why) {
  const igtl::PointMessage::Pointer m = unpacked<igtl::PointMessage>(msg, "POINT", why);
  if (!m) return false;
  points.clear();
  for (int i = 0; i < m->GetNumberOfPointElement(); ++i) {
    igtl::PointElement::Pointer e;
    m->GetPointElement(i, e);
    NamedPoint p;
    p.name = e->GetName();
    p.group = e->GetGroupName();
    float x = 0, y = 0, z = 0;
    e->GetPosition(x, y, z);
    p.position = {x, y, z};
    p.radius = e->GetRadius();
    points.push_back(std::move(p));
  }
  return true;
}

bool unpackPolyLine(const Message& msg, std::vector<Point3>& points, std::string& why) {
  const igtl::PolyDataMessage::Pointer m = unpacked<igtl::PolyDataMessage>(msg, "POLYDATA", why);
  if (!m) return false;
  points.clear();
  igtl::PolyDataPointArray* pts = m->GetPoints();
  if (!pts) return true;
  for (int i = 0; i < pts->GetNumberOfPoints(); ++i) {
    float x = 0, y = 0, z = 0;
    pts->GetPoint(static_cast<unsigned>(i), x, y, z);
    points.push_back({x, y, z});
  }
  return true;
}

// ---- Connection ----

Connection::Connection(int fd, std::string peer) : fd_(fd), peer_(std::move(peer)) {}

Connection::~Connection() { close(); }

Connection::Connection(Connection&& o) noexcept : fd_(o.fd_), peer_(std::move(o.peer_)) { o.fd_ = -1; }

Connection& Connection::operator=(Connection&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    peer_ = std::move(o.peer_);
    o.fd_ = -1;
  }
  return *this;
}

void Connection::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool Connection::readable(std::chrono::milliseconds wait) const {
  if (fd_ < 0) return true;  // receive() says why
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(std::max<long long>(wait.count(), 0))) != 0;
}

void Connection::setSendBuffer(int bytes) {
  if (fd_ >= 0) ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &bytes, sizeof bytes);
}

Received Connection::readExactly(std::uint8_t* data, std::size_t n, Clock::time_point deadline,
                                 std::size_t& got) {
  got = 0;
  while (got < n) {
    const ssize_t r = ::recv(fd_, data + got, n - got, 0);
    if (r > 0) {
      got += static_cast<std::size_t>(r);
      continue;
    }
    if (r == 0) return Received::kClosed;
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) return Received::kClosed;  // reset
    pollfd p{fd_, POLLIN, 0};
    const int left = msLeft(deadline);
    if (left == 0) return Received::kTimeout;
    const int pr = ::poll(&p, 1, left);
    if (pr == 0) return Received::kTimeout;
    if (pr < 0 && errno != EINTR) return Received::kClosed;
  }
  return Received::kOk;
}

Received Connection::receive(Message& msg, std::chrono::milliseconds timeout,
                             const ReceiveLimits& limits, std::string& why) {
  why.clear();
  if (fd_ < 0) {
    why = "not connected";
    return Received::kClosed;
  }
  const Clock::time_point deadline = Clock::now() + timeout;
  std::uint8_t raw[kHeaderBytes];
  std::size_t got = 0;
  Received r = readExactly(raw, kHeaderBytes, deadline, got);
  if (r == Received::kClosed) {
    why = got == 0 ? "the peer closed the connection"
                   : "the peer closed the connection in a header (" + std::to_string(got) + " of " +
                         std::to_string(kHeaderBytes) + " bytes)";
    return r;
  }
  if (r == Received::kTimeout) {
    why = got == 0 ? "no message within " + std::to_string(timeout.count()) + " ms"
                   : "a header cut short (" + std::to_string(got) + " of " +
                         std::to_string(kHeaderBytes) + " bytes within " +
                         std::to_string(timeout.count()) + " ms)";
    return r;
  }
  igtl_header h;
  std::memcpy(&h, raw, kHeaderBytes);
  igtl_header_convert_byte_order(&h);
  std::string type, device;
  if (!headerText(h.name, IGTL_HEADER_TYPE_SIZE, type) || type.empty()) {
    why = "a header whose message type is not printable text";
    return Received::kMalformed;
  }
  if (!headerText(h.device_name, IGTL_HEADER_NAME_SIZE, device)) {
    why = type + ": a device name that is not printable text";
    return Received::kMalformed;
  }
  if (h.version != IGTL_HEADER_VERSION) {
    why = type + " '" + device + "': header version " + std::to_string(h.version) +
          " (1 expected: protocol version 2)";
    return Received::kMalformed;
  }
  if (!limits.types.empty() &&
      std::find(limits.types.begin(), limits.types.end(), type) == limits.types.end()) {
    std::string accepted;
    for (const std::string& t : limits.types) accepted += (accepted.empty() ? "" : ", ") + t;
    why = "a " + type + " message '" + device + "' (accepted: " + accepted + ")";
    return Received::kMalformed;
  }
  if (h.body_size > limits.max_body) {
    why = type + " '" + device + "': a body of " + std::to_string(h.body_size) +
          " bytes (at most " + std::to_string(limits.max_body) + ")";
    return Received::kMalformed;
  }
  msg.type = type;
  msg.device = device;
  msg.packed.assign(raw, raw + kHeaderBytes);
  msg.packed.resize(kHeaderBytes + h.body_size);
  r = readExactly(msg.packed.data() + kHeaderBytes, h.body_size, deadline, got);
  if (r != Received::kOk) {
    why = type + " '" + device + "': " +
          (r == Received::kClosed ? "the peer closed the connection in the body ("
                                  : "a body cut short (") +
          std::to_string(got) + " of " + std::to_string(h.body_size) + " bytes)";
    return r;
  }
  const igtl_uint64 crc = crc64(msg.packed.data() + kHeaderBytes, h.body_size, 0ULL);
  if (crc != h.crc) {
    why = type + " '" + device + "': bad CRC (the body does not match its checksum)";
    return Received::kMalformed;
  }
  return Received::kOk;
}

bool Connection::sendRaw(const std::uint8_t* data, std::size_t n, std::chrono::milliseconds timeout,
                         std::string& why) {
  if (fd_ < 0) {
    why = "not connected";
    return false;
  }
  const Clock::time_point deadline = Clock::now() + timeout;
  std::size_t sent = 0;
  while (sent < n) {
    const ssize_t r = ::send(fd_, data + sent, n - sent, MSG_NOSIGNAL);
    if (r > 0) {
      sent += static_cast<std::size_t>(r);
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      why = errnoText("the peer is gone");
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    const int left = msLeft(deadline);
    if (left == 0 || ::poll(&p, 1, left) == 0) {
      why = "the peer does not read: " + std::to_string(n - sent) + " bytes not sent within " +
            std::to_string(timeout.count()) + " ms";
      return false;
    }
  }
  return true;
}

bool Connection::send(const Bytes& bytes, std::chrono::milliseconds timeout, std::string& why) {
  return sendRaw(bytes.data(), bytes.size(), timeout, why);
}

// ---- Server ----

Server::Server(int port) {
  if (port < 0 || port > 65535) throw std::runtime_error("port " + std::to_string(port) + ": not 0 to 65535");
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(errnoText("socket"));
  const int yes = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // 127.0.0.1 only
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd_, 4) != 0 ||
      !setNonBlocking(fd_)) {
    const std::string why = errnoText(("127.0.0.1:" + std::to_string(port)).c_str());
    ::close(fd_);
    throw std::runtime_error(why);
  }
  socklen_t len = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

Server::~Server() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<Connection> Server::accept(std::chrono::milliseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (true) {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    const int c = ::accept4(fd_, reinterpret_cast<sockaddr*>(&a), &len, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (c >= 0) {
      const int yes = 1;
      ::setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
      return Connection(c, peerOf(a));
    }
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNABORTED) {
      return std::nullopt;
    }
    pollfd p{fd_, POLLIN, 0};
    const int left = msLeft(deadline);
    if (left == 0 || ::poll(&p, 1, left) == 0) return std::nullopt;
  }
}

int Server::refuseWaiting(const std::string& device, const std::string& why) {
  int n = 0;
  while (std::optional<Connection> c = accept(std::chrono::milliseconds(0))) {
    std::string ignored;
    c->send(packStatus(device, {kStatusBusy, "BUSY", why}), std::chrono::milliseconds(100), ignored);
    ++n;
  }
  return n;
}

std::optional<Connection> connectLoopback(int port, std::chrono::milliseconds timeout, std::string& why) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    why = errnoText("socket");
    return std::nullopt;
  }
  Connection c(fd, "127.0.0.1:" + std::to_string(port));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    if (errno != EINPROGRESS) {
      why = errnoText(("127.0.0.1:" + std::to_string(port)).c_str());
      return std::nullopt;
    }
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) != 1) {
      why = "127.0.0.1:" + std::to_string(port) + ": no answer within " + std::to_string(timeout.count()) + " ms";
      return std::nullopt;
    }
    int err = 0;
    socklen_t len = sizeof err;
    ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    if (err != 0) {
      why = "127.0.0.1:" + std::to_string(port) + ": " + std::strerror(err);
      return std::nullopt;
    }
  }
  const int yes = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  return c;
}

}  // namespace needlelab::igtlink
