#pragma once

// A stream of frames to one OpenIGTLink client, from a thread of its own: the window
// publishes what it shows (cheap, never waits on the network) and the streamer's thread
// accepts a client on 127.0.0.1 and sends it the newest frame. A slow client misses frames
// rather than holding anything up; one that does not read for `send_timeout` is dropped.

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "igtl/igtl_link.h"

namespace needlelab::igtlink {

class FrameStreamer {
 public:
  struct State {
    bool listening = false;
    int port = 0;
    std::string client;  ///< "127.0.0.1:54321" while one is connected.
    std::string error;   ///< The last problem (a dropped client), or empty.
    long long frames_sent = 0;
  };

  FrameStreamer() = default;
  ~FrameStreamer();
  FrameStreamer(const FrameStreamer&) = delete;
  FrameStreamer& operator=(const FrameStreamer&) = delete;

  /// Listens on 127.0.0.1:port (0: any free one) and starts the thread; throws
  /// std::runtime_error if it cannot listen. A running streamer is stopped first.
  void start(int port, std::chrono::milliseconds send_timeout = std::chrono::seconds(1));
  /// Closes the client and the server and joins the thread.
  void stop();
  /// The newest frame (messages sent in order); replaces a frame not sent yet.
  void publish(std::vector<Bytes> frame);
  /// Messages sent once to each client when it connects, and again when they change.
  void publishOnce(std::vector<Bytes> messages);
  [[nodiscard]] State state() const;

 private:
  void loop(std::chrono::milliseconds send_timeout);

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::vector<Bytes> frame_, once_;
  long long frame_generation_ = 0, once_generation_ = 0;
  State state_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
};

}  // namespace needlelab::igtlink
