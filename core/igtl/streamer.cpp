#include "igtl/streamer.h"

namespace needlelab::igtlink {

FrameStreamer::~FrameStreamer() { stop(); }

void FrameStreamer::start(int port, std::chrono::milliseconds send_timeout) {
  stop();
  auto server = std::make_unique<Server>(port);  // throws: nothing started
  {
    std::lock_guard lock(mutex_);
    stop_ = false;
    state_ = State{};
    state_.listening = true;
    state_.port = server->port();
    server_ = std::move(server);
  }
  thread_ = std::thread([this, send_timeout] { loop(send_timeout); });
}

void FrameStreamer::stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  server_.reset();
  state_.listening = false;
  state_.client.clear();
}

void FrameStreamer::publish(std::vector<Bytes> frame) {
  {
    std::lock_guard lock(mutex_);
    frame_ = std::move(frame);
    ++frame_generation_;
  }
  wake_.notify_all();
}

void FrameStreamer::publishOnce(std::vector<Bytes> messages) {
  {
    std::lock_guard lock(mutex_);
    once_ = std::move(messages);
    ++once_generation_;
  }
  wake_.notify_all();
}

FrameStreamer::State FrameStreamer::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

void FrameStreamer::loop(std::chrono::milliseconds send_timeout) {
  using namespace std::chrono_literals;
  std::optional<Connection> client;
  long long sent_frame = -1, sent_once = -1;
  auto drop = [&](const std::string& why) {
    std::lock_guard lock(mutex_);
    state_.error = "client " + client->peer() + ": " + why;
    state_.client.clear();
    client.reset();
  };
  while (true) {
    {
      std::lock_guard lock(mutex_);
      if (stop_) return;
    }
    if (!client) {
      client = server_->accept(100ms);
      if (!client) continue;
      sent_frame = sent_once = -1;
      std::lock_guard lock(mutex_);
      state_.client = client->peer();
      state_.error.clear();
      continue;
    }
    server_->refuseWaiting("Status", "busy: streaming to " + client->peer());
    std::vector<Bytes> once, frame;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, 100ms, [&] {
        return stop_ || frame_generation_ != sent_frame || once_generation_ != sent_once;
      });
      if (stop_) return;
      if (once_generation_ != sent_once) once = once_;
      if (frame_generation_ != sent_frame) frame = frame_;
      sent_once = once_generation_;
      sent_frame = frame_generation_;
    }
    std::string why;
    bool ok = true;
    for (const Bytes& b : once) ok = ok && client->send(b, send_timeout, why);
    for (const Bytes& b : frame) ok = ok && client->send(b, send_timeout, why);
    if (!ok) {
      drop(why);
      continue;
    }
    if (!frame.empty()) {
      std::lock_guard lock(mutex_);
      ++state_.frames_sent;
    }
    // A client that closed is noticed by the next send, or here when it said goodbye.
    if (client->readable(0ms)) {
      Message m;
      const Received r = client->receive(m, 100ms, {}, why);
      if (r == Received::kClosed || r == Received::kMalformed) drop(why);
    }
  }
}

}  // namespace needlelab::igtlink
