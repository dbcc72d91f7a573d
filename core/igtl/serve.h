#pragma once

// A controlled insertion served over OpenIGTLink (docs/OPENIGTLINK.md): streamed to a viewer
// (3D Slicer) or closed through a needle outside (hardware in the loop). Frames: the slice
// frame in mm, x the depth (insertion axis), y lateral, z 0.

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "control/control_run.h"
#include "igtl/igtl_link.h"

namespace needlelab::igtlink {

// The device names.
inline constexpr const char* kNeedleTip = "NeedleTip";
inline constexpr const char* kNeedleBase = "NeedleBase";
inline constexpr const char* kTemplate = "Template";
inline constexpr const char* kNeedleShape = "NeedleShape";
inline constexpr const char* kTargets = "Targets";
inline constexpr const char* kStatus = "Status";
inline constexpr const char* kBaseCommand = "BaseCommand";
inline constexpr const char* kTemplateCommand = "TemplateCommand";
/// STRING "x_base y_base y_template" in mm, exactly (shortest round-trip decimals): the
/// insertion and both lateral commands in one message, sent after the two TRANSFORMs.
inline constexpr const char* kCommand = "Command";
/// STRING "F": with the bevel input, the fraction of the next move's new contact points to
/// place with the bevel turned by 180° (a robot spins the needle for that share of the move);
/// sent before Command, which it applies to.
inline constexpr const char* kBevelCommand = "BevelCommand";
inline constexpr const char* kTipMeasured = "TipMeasured";

/// The pose of a tip y = [x, y, slope]: at (x, y, 0), rotated about z by atan(slope).
[[nodiscard]] Matrix4 tipPose(const TipState& y);
/// A tip measured as a TRANSFORM (translation and the rotation about z; any other rotation
/// is out of range) or as a STRING "x y slope" (decimal numbers). False with `why`.
bool tipFromMessage(const Message& msg, TipState& y, std::string& why);
/// Inputs [x_base, y_base, y_template] from a STRING Command. False with `why`.
bool inputsFromCommand(const std::string& text, Inputs& u, std::string& why);
/// The Command text of inputs.
[[nodiscard]] std::string commandText(const Inputs& u);
/// The turned fraction F in [0, 1] from a STRING BevelCommand. False with `why`.
bool bevelFromCommand(const std::string& text, double& fraction, std::string& why);

struct ServeOptions {
  /// Loop: the longest wait for a measurement; stream: for the client to take a step's data.
  std::chrono::milliseconds timeout{10000};
  /// Stream: a pause between steps (0: as fast as the client reads).
  std::chrono::milliseconds interval{0};
  /// Loop: the measurement's device name (what the tracker sends).
  std::string measurement_device = kTipMeasured;
  /// Loop: a measured tip farther than this (x or y) from where the controller's model puts
  /// it, or with |slope| > max_slope, is out of range and stops the run.
  double max_deviation_mm = 20.0;
  double max_slope = 1.0;
  ReceiveLimits limits{kDefaultMaxBody, {"TRANSFORM", "STRING", "STATUS"}};
  /// Called after every step (for a progress line); may be empty.
  std::function<void(const StepRecord&)> on_step;
};

/// How a served run ended.
struct ServeOutcome {
  bool link_ok = true;   ///< False: the run was stopped by the link (reason in `reason`).
  std::string reason;    ///< The link's problem, or empty.
  int steps = 0;         ///< Steps in the run's history.
  int refused = 0;       ///< Other clients refused while this one was served.
};

/// Stream: `targets` once, the start, then every step of `run` to its end (see the device
/// names above), a final STATUS, and returns. A client that does not read within
/// options.timeout or goes away stops the streaming (the run is left where it was).
/// `server`, if given, refuses other clients meanwhile.
ServeOutcome streamRun(ControlRun& run, Connection& client, const std::vector<NamedPoint>& targets,
                       const ServeOptions& options, Server* server = nullptr);

/// Loop: sends the start command, then for every measurement of the tip (device
/// options.measurement_device) observes it and sends the next command (BaseCommand,
/// TemplateCommand, Command), until the run ends; a timeout, a disconnect, a malformed or an
/// out-of-range message stops the run (ControlRun::stopExternally, a safety abort carrying
/// the reason), resends the last command to hold it, and sends a STATUS with the reason.
/// `covariance` is the measurements' error covariance given to the run's filter.
ServeOutcome loopRun(ControlRun& run, Connection& client, const Eigen::Matrix3d& covariance,
                     const ServeOptions& options, Server* server = nullptr);

}  // namespace needlelab::igtlink
