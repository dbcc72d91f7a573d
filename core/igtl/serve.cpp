#include "igtl/serve.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "io/numbers.h"

namespace needlelab::igtlink {

namespace {

/// The template's position along the insertion axis (its x), from the run's scene.
double templateX(const ControlRun& run) { return run.plant().model().scene().needle_template.x_mm; }

std::string statusLine(const ControlRun& run, int step) {
  std::ostringstream s;
  s << "step=" << step << " state=" << (run.finished() ? "finished" : "running");
  if (run.finished()) {
    s << " stop=" << stopReasonName(run.stopReason());
    if (!run.message().empty()) s << " message=" << run.message();
  }
  const TipState tip = run.plant().tip();
  const TipState g = run.goal();
  s << " error_mm=" << std::hypot(tip[0] - g[0], tip[1] - g[1]);
  return s.str();
}

/// The configuration messages of the run's plant now: tip, base, template and shape.
std::vector<Bytes> framesOf(const ControlRun& run) {
  const Inputs& u = run.plant().inputs();
  std::vector<Bytes> out;
  out.push_back(packTransform(kNeedleTip, tipPose(run.plant().tip())));
  out.push_back(packTransform(kNeedleBase, planarPose(u[0], u[1], 0.0, 0.0)));
  out.push_back(packTransform(kTemplate, planarPose(templateX(run), u[2], 0.0, 0.0)));
  const NeedleShape shape = run.plant().model().shape(run.plantState());
  std::vector<Point3> line(shape.x_mm.size());
  for (std::size_t i = 0; i < line.size(); ++i) line[i] = {shape.x_mm[i], shape.y_mm[i], 0.0};
  out.push_back(packPolyLine(kNeedleShape, line));
  return out;
}

bool sendAll(Connection& c, const std::vector<Bytes>& messages, std::chrono::milliseconds timeout,
             std::string& why) {
  for (const Bytes& b : messages) {
    if (!c.send(b, timeout, why)) return false;
  }
  return true;
}

std::vector<Bytes> commandMessages(const ControlRun& run, const Inputs& u) {
  std::vector<Bytes> out = {packTransform(kBaseCommand, planarPose(u[0], u[1], 0.0, 0.0)),
                            packTransform(kTemplateCommand, planarPose(templateX(run), u[2], 0.0, 0.0))};
  if (selectsBevel(run.settings().inputs)) {  // the bevel's share of the move, before the move
    const double f = run.history().empty() ? 0.0 : run.history().back().bevel_fraction;
    out.push_back(packString(kBevelCommand, shortestDecimal(f)));
  }
  out.push_back(packString(kCommand, commandText(u)));
  return out;
}

std::string seconds(std::chrono::milliseconds t) {
  std::ostringstream s;
  s << static_cast<double>(t.count()) / 1000.0 << " s";
  return s.str();
}

}  // namespace

Matrix4 tipPose(const TipState& y) { return planarPose(y[0], y[1], 0.0, std::atan(y[2])); }

bool tipFromMessage(const Message& msg, TipState& y, std::string& why) {
  if (msg.type == "STRING") {
    std::string text;
    if (!unpackString(msg, text, why)) return false;
    std::istringstream in(text);
    std::string a, b, c, extra;
    in >> a >> b >> c >> extra;
    const std::optional<double> x = parseDecimal(a), l = parseDecimal(b), k = parseDecimal(c);
    if (!x || !l || !k || !extra.empty()) {
      why = "STRING '" + msg.device + "': '" + text + "' is not \"x y slope\" (three decimal numbers)";
      return false;
    }
    y = {*x, *l, *k};
    return true;
  }
  Matrix4 m;
  if (!unpackTransform(msg, m, why)) return false;
  // A rotation about z only (the slice plane), within the tracker's rounding.
  constexpr double kTol = 1e-3;
  if (std::abs(m[2][2] - 1.0) > kTol || std::abs(m[0][2]) > kTol || std::abs(m[1][2]) > kTol ||
      std::abs(m[2][0]) > kTol || std::abs(m[2][1]) > kTol) {
    why = "TRANSFORM '" + msg.device + "': a rotation out of the slice plane (about z only expected)";
    return false;
  }
  const double angle = std::atan2(m[1][0], m[0][0]);
  if (std::abs(angle) >= 1.5) {
    why = "TRANSFORM '" + msg.device + "': the tip points backwards or across the insertion axis";
    return false;
  }
  y = {m[0][3], m[1][3], std::tan(angle)};
  return true;
}

std::string commandText(const Inputs& u) {
  return shortestDecimal(u[0]) + " " + shortestDecimal(u[1]) + " " + shortestDecimal(u[2]);
}

bool bevelFromCommand(const std::string& text, double& fraction, std::string& why) {
  std::istringstream in(text);
  std::string a, extra;
  in >> a >> extra;
  const std::optional<double> f = parseDecimal(a);
  if (!f || !extra.empty() || !(*f >= 0.0 && *f <= 1.0)) {
    why = "BevelCommand '" + text + "' is not a fraction in [0, 1]";
    return false;
  }
  fraction = *f;
  return true;
}

bool inputsFromCommand(const std::string& text, Inputs& u, std::string& why) {
  std::istringstream in(text);
  std::string a, b, c, extra;
  in >> a >> b >> c >> extra;
  const std::optional<double> x = parseDecimal(a), yb = parseDecimal(b), yt = parseDecimal(c);
  if (!x || !yb || !yt || !extra.empty()) {
    why = "Command '" + text + "' is not \"x_base y_base y_template\"";
    return false;
  }
  u = {*x, *yb, *yt};
  return true;
}

ServeOutcome streamRun(ControlRun& run, Connection& client, const std::vector<NamedPoint>& targets,
                       const ServeOptions& options, Server* server) {
  ServeOutcome out;
  std::string why;
  auto fail = [&] {
    out.link_ok = false;
    out.reason = "client " + client.peer() + ": " + why;
    out.steps = static_cast<int>(run.history().size());
    return out;
  };
  std::vector<Bytes> first = {packPoints(kTargets, targets)};
  for (Bytes& b : framesOf(run)) first.push_back(std::move(b));
  first.push_back(packString(kStatus, statusLine(run, -1)));
  if (!sendAll(client, first, options.timeout, why)) return fail();
  while (!run.finished()) {
    const StepRecord& r = run.step();
    if (options.on_step) options.on_step(r);
    std::vector<Bytes> frame = framesOf(run);
    frame.push_back(packString(kStatus, statusLine(run, r.step)));
    if (!sendAll(client, frame, options.timeout, why)) return fail();
    if (server) out.refused += server->refuseWaiting(kStatus, "busy: serving " + client.peer());
    if (options.interval.count() > 0) std::this_thread::sleep_for(options.interval);
  }
  const Status done{kStatusOk, stopReasonName(run.stopReason()), statusLine(run, static_cast<int>(run.history().size()) - 1)};
  if (!client.send(packStatus(kStatus, done), options.timeout, why)) return fail();
  out.steps = static_cast<int>(run.history().size());
  return out;
}

ServeOutcome loopRun(ControlRun& run, Connection& client, const Eigen::Matrix3d& covariance,
                     const ServeOptions& options, Server* server) {
  ServeOutcome out;
  Inputs held = run.initialInputs();
  std::string why;
  // The link failed: stop the run, hold the last command, say why (if the client still listens).
  auto stop = [&](const std::string& reason, int code, const char* error_name) {
    out.link_ok = false;
    out.reason = reason;
    run.stopExternally(StopReason::kSafetyAbort, "link: " + reason);
    std::string ignored;
    std::vector<Bytes> last = commandMessages(run, held);
    last.push_back(packStatus(kStatus, {code, error_name, reason}));
    last.push_back(packString(kStatus, statusLine(run, static_cast<int>(run.history().size()) - 1)));
    sendAll(client, last, options.timeout, ignored);
    out.steps = static_cast<int>(run.history().size());
    return out;
  };
  if (!sendAll(client, commandMessages(run, held), options.timeout, why)) {
    return stop(why, kStatusTimeOut, "SEND");
  }
  bool started = false;
  while (!run.finished()) {
    // The measurement of the last command; other devices' messages are ignored meanwhile.
    const auto deadline = std::chrono::steady_clock::now() + options.timeout;
    Message msg;
    TipMeasurement m;
    m.covariance = covariance;
    bool have = false;
    while (!have) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      // While waiting, other clients are told they are not served (every 50 ms).
      while (left.count() > 0 && !client.readable(std::min(left, std::chrono::milliseconds(50)))) {
        if (server) out.refused += server->refuseWaiting(kStatus, "busy: serving " + client.peer());
        left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      }
      const Received got = client.receive(msg, std::max(left, std::chrono::milliseconds(0)), options.limits, why);
      if (got == Received::kTimeout) {
        return stop("no " + options.measurement_device + " within " + seconds(options.timeout) +
                        (why.starts_with("no message") ? std::string() : " (" + why + ")"),
                    kStatusTimeOut, "TIME_OUT");
      }
      if (got == Received::kClosed) return stop("client " + client.peer() + ": " + why, kStatusTimeOut, "DISCONNECTED");
      if (got == Received::kMalformed) {
        return stop("malformed message: " + why,
                    why.find("CRC") != std::string::npos ? kStatusChecksumError : kStatusUnknownInstruction,
                    "MALFORMED");
      }
      if (msg.type == "STATUS") {
        Status s;
        if (!unpackStatus(msg, s, why)) return stop("malformed message: " + why, kStatusUnknownInstruction, "MALFORMED");
        if (s.code != kStatusOk) return stop("the client reported: " + s.error_name + " " + s.text, s.code, "CLIENT");
        continue;
      }
      if (msg.device != options.measurement_device) continue;
      if (!tipFromMessage(msg, m.y, why)) return stop("malformed message: " + why, kStatusUnknownInstruction, "MALFORMED");
      have = true;
    }
    // Out of range: far from where the controller's model of the needle puts the tip.
    const TipState model = run.plant().tip();
    const double dx = std::abs(m.y[0] - model[0]), dy = std::abs(m.y[1] - model[1]);
    if (dx > options.max_deviation_mm || dy > options.max_deviation_mm || std::abs(m.y[2]) > options.max_slope) {
      std::ostringstream s;
      s << "out of range: " << options.measurement_device << " (" << m.y[0] << ", " << m.y[1]
        << ", slope " << m.y[2] << ") is " << std::max(dx, dy) << " mm from the model's tip (at most "
        << options.max_deviation_mm << " mm, |slope| at most " << options.max_slope << ")";
      return stop(s.str(), kStatusOverflow, "OUT_OF_RANGE");
    }
    if (!started) {
      run.observeStart(m);
      started = true;
    } else {
      const StepRecord& r = run.observe(&m);
      if (options.on_step) options.on_step(r);
    }
    if (run.finished()) break;
    const StepRecord& r = run.command();
    if (!run.awaitingMeasurement()) {  // the step ended the run without a move to measure
      if (options.on_step) options.on_step(r);
      break;
    }
    held = r.inputs;
    if (!sendAll(client, commandMessages(run, held), options.timeout, why)) {
      return stop(why, kStatusTimeOut, "SEND");
    }
  }
  const Status done{kStatusOk, stopReasonName(run.stopReason()), statusLine(run, static_cast<int>(run.history().size()) - 1)};
  const std::vector<Bytes> last = {
      packString(kStatus, statusLine(run, static_cast<int>(run.history().size()) - 1)),
      packStatus(kStatus, done)};
  if (!sendAll(client, last, options.timeout, why)) {
    out.link_ok = false;
    out.reason = "client " + client.peer() + ": " + why;
  }
  out.steps = static_cast<int>(run.history().size());
  return out;
}

}  // namespace needlelab::igtlink
