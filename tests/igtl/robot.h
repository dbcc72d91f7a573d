#pragma once

// The test "robot": a needle outside NeedleLab, simulated with NeedleLab's own Plant, that
// obeys `needlelab serve --mode loop` over OpenIGTLink: each Command moves its needle, and
// it answers with the tip it measures (ideal sensing) as TipMeasured.

#include <chrono>
#include <functional>
#include <string>

#include "control/plant.h"
#include "igtl/igtl_link.h"
#include "igtl/serve.h"
#include "io/numbers.h"

namespace needlelab::test {

struct RobotResult {
  int commands = 0;           ///< Commands obeyed (the start's included).
  int bevel_commands = 0;     ///< BevelCommands received (with the bevel input).
  TipState tip = TipState::Zero();  ///< Its needle's tip at the end.
  igtlink::Status status;     ///< The server's last STATUS.
  bool got_status = false;
  std::string error;          ///< Why it stopped otherwise.
};

/// Obeys the server on `c` until its final STATUS or the end of the connection. `transform`:
/// measurements as TRANSFORM (float32, as a tracker sends) instead of exact STRINGs.
/// `after_command(k)` is called after the k-th command was answered.
inline RobotResult runRobot(igtlink::Connection& c, const NeedleModel& model, bool transform,
                            const std::function<void(int)>& after_command = {}) {
  using namespace std::chrono_literals;
  RobotResult out;
  Plant plant(model);
  igtlink::ReceiveLimits limits{igtlink::kDefaultMaxBody, {"TRANSFORM", "STRING", "STATUS"}};
  while (true) {
    igtlink::Message msg;
    std::string why;
    const igtlink::Received got = c.receive(msg, 30s, limits, why);
    if (got != igtlink::Received::kOk) {
      out.error = why;
      return out;
    }
    if (msg.type == "STATUS") {
      out.got_status = igtlink::unpackStatus(msg, out.status, why);
      if (out.status.code == igtlink::kStatusOk && out.status.error_name.empty()) continue;
      return out;
    }
    std::string text;
    if (msg.type == "STRING" && msg.device == igtlink::kBevelCommand) {  // for the next move
      double f = 0.0;
      if (!igtlink::unpackString(msg, text, why) || !igtlink::bevelFromCommand(text, f, why)) {
        out.error = why;
        return out;
      }
      plant.setBevelTurnedFraction(f);
      ++out.bevel_commands;
      continue;
    }
    if (msg.type != "STRING" || msg.device != igtlink::kCommand) continue;
    Inputs u;
    if (!igtlink::unpackString(msg, text, why) || !igtlink::inputsFromCommand(text, u, why)) {
      out.error = why;
      return out;
    }
    if (out.commands == 0) {
      plant.reset(u[1]);  // the start: base and template at the entry, the tip at the skin
      if (plant.inputs() != u) {
        out.error = "the start command " + text + " is not the start configuration";
        return out;
      }
    } else if (!plant.moveTo(u).converged) {
      out.error = "the needle did not converge at " + text;
      return out;
    }
    ++out.commands;
    out.tip = plant.tip();
    const igtlink::Bytes m =
        transform ? igtlink::packTransform(igtlink::kTipMeasured, igtlink::tipPose(out.tip))
                  : igtlink::packString(igtlink::kTipMeasured, shortestDecimal(out.tip[0]) + " " +
                                                                 shortestDecimal(out.tip[1]) + " " +
                                                                 shortestDecimal(out.tip[2]));
    if (!c.send(m, 10s, why)) {
      out.error = why;
      return out;
    }
    if (after_command) after_command(out.commands);
  }
}

}  // namespace needlelab::test
