#include "igtl_server_dialog.h"

#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "document.h"
#include "igtl/serve.h"
#include "igtl/streamer.h"
#include "simulation_presenter.h"

namespace needlelab::ui {

IgtlServerDialog::IgtlServerDialog(const Document& doc, const SimulationPresenter& sim, QWidget* parent)
    : QDialog(parent), doc_(doc), sim_(sim), streamer_(std::make_unique<igtlink::FrameStreamer>()) {
  setWindowTitle(tr("OpenIGTLink server"));
  setObjectName("igtl_server_dialog");
  auto* form = new QFormLayout;
  port_ = new QSpinBox;
  port_->setObjectName("igtl_port");
  port_->setRange(0, 65535);
  port_->setValue(igtlink::kDefaultPort);
  port_->setToolTip(tr("TCP port on 127.0.0.1 (18944 is 3D Slicer's default; 0: any free port)"));
  form->addRow(tr("Port"), port_);
  mode_ = new QComboBox;
  mode_->setObjectName("igtl_mode");
  mode_->addItem(tr("stream what the window shows"));
  mode_->addItem(tr("hardware in the loop (needlelab serve --mode loop)"));
  mode_->setItemData(1, 0, Qt::UserRole - 1);  // disabled: the command line's
  mode_->setToolTip(tr("Hardware in the loop runs from the command line: needlelab serve --mode loop"));
  form->addRow(tr("Mode"), mode_);
  auto* status = new QHBoxLayout;
  light_ = new QLabel;
  light_->setObjectName("igtl_light");
  light_->setFixedSize(14, 14);
  state_ = new QLabel;
  state_->setObjectName("igtl_state");
  state_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  status->addWidget(light_);
  status->addWidget(state_, 1);
  form->addRow(tr("Status"), status);
  start_ = new QPushButton(tr("Start"));
  start_->setObjectName("igtl_start");
  connect(start_, &QPushButton::clicked, this, [this] {
    if (serving()) {
      stopServer();
    } else {
      startServer();
    }
  });
  auto* help = new QLabel(tr("3D Slicer: OpenIGTLinkIF → add a Client connector to localhost and this port, Active. "
      "Devices: NeedleTip, NeedleBase, Template, NeedleShape, Targets, Status "
      "(docs/OPENIGTLINK.md)."));
  help->setWordWrap(true);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(start_);
  layout->addWidget(help);
  timer_ = new QTimer(this);
  timer_->setInterval(100);
  connect(timer_, &QTimer::timeout, this, [this] {
    publish();
    refresh();
  });
  refresh();
}

IgtlServerDialog::~IgtlServerDialog() = default;

bool IgtlServerDialog::startServer() {
  try {
    streamer_->start(port_->value());
  } catch (const std::runtime_error& e) {
    state_->setText(tr("cannot listen: %1").arg(QString::fromUtf8(e.what())));
    light_->setStyleSheet("background: #c62828; border-radius: 7px;");
    return false;
  }
  published_key_ = -1;
  published_targets_key_ = 0;
  timer_->start();
  publish();
  refresh();
  return true;
}

void IgtlServerDialog::stopServer() {
  timer_->stop();
  streamer_->stop();
  refresh();
}

bool IgtlServerDialog::serving() const { return streamer_->state().listening; }

int IgtlServerDialog::listeningPort() const {
  const igtlink::FrameStreamer::State s = streamer_->state();
  return s.listening ? s.port : 0;
}

QString IgtlServerDialog::stateText() const { return state_->text(); }

void IgtlServerDialog::refresh() {
  const igtlink::FrameStreamer::State s = streamer_->state();
  QString color = "#9e9e9e", text = tr("stopped");
  if (s.listening && !s.client.empty()) {
    color = "#2e7d32";
    text = tr("streaming to %1 (%2 frames)").arg(QString::fromStdString(s.client)).arg(s.frames_sent);
  } else if (s.listening) {
    color = "#f9a825";
    text = tr("listening on 127.0.0.1:%1, no client").arg(s.port);
    if (!s.error.empty()) text += tr(" (last: %1)").arg(QString::fromStdString(s.error));
  }
  light_->setStyleSheet(QString("background: %1; border-radius: 7px;").arg(color));
  light_->setToolTip(text);
  state_->setText(text);
  start_->setText(s.listening ? tr("Stop") : tr("Start"));
  port_->setEnabled(!s.listening);
}

void IgtlServerDialog::publish() {
  if (!serving()) return;
  const Phantom& phantom = doc_.phantom();
  // The targets, once per client and again when they change.
  std::size_t targets_key = phantom.targets.size() + 1;
  for (const Target& t : phantom.targets) {
    targets_key = targets_key * 31 + (std::hash<double>{}(t.depth_mm) ^ (std::hash<double>{}(t.y_mm) << 1) ^
                                      std::hash<std::string>{}(t.name) ^ static_cast<std::size_t>(t.id));
  }
  if (targets_key != published_targets_key_) {
    std::vector<igtlink::NamedPoint> points;
    for (const Target& t : phantom.targets) {
      points.push_back({t.name.empty() ? "Target " + std::to_string(t.id) : t.name, "Targets",
                        {t.depth_mm, t.y_mm, 0.0}, 1.0});
    }
    streamer_->publishOnce({igtlink::packPoints(igtlink::kTargets, points)});
    published_targets_key_ = targets_key;
  }
  // The live needle: its shape, tip, base and template, when a step or a new run changed it.
  const SimSnapshot& snap = sim_.lastSnapshot();
  const std::vector<StepRecord>& steps = sim_.liveSteps();
  const long long key = static_cast<long long>(snap.generation) * 1000003LL +
                        static_cast<long long>(steps.size()) * 2 + (snap.running ? 1 : 0);
  if (key == published_key_ || snap.needle.x_mm.empty()) return;
  published_key_ = key;
  const Inputs u = steps.empty() ? snap.initial_inputs : steps.back().inputs;
  const NeedleShape& n = snap.needle;
  const TipState tip{n.x_mm.back(), n.y_mm.back(), n.slope.back()};
  std::vector<igtlink::Point3> line(n.x_mm.size());
  for (std::size_t i = 0; i < line.size(); ++i) line[i] = {n.x_mm[i], n.y_mm[i], 0.0};
  const double template_x = phantom.scene.needle_template.x_mm;
  std::string status = "step=" + std::to_string(static_cast<int>(steps.size()) - 1) + " state=" +
                       (snap.stop != StopReason::kRunning ? "finished" : snap.running ? "running" : "paused");
  if (snap.stop != StopReason::kRunning) status += std::string(" stop=") + stopReasonName(snap.stop);
  streamer_->publish({igtlink::packTransform(igtlink::kNeedleTip, igtlink::tipPose(tip)),
                      igtlink::packTransform(igtlink::kNeedleBase, igtlink::planarPose(u[0], u[1], 0, 0)),
                      igtlink::packTransform(igtlink::kTemplate, igtlink::planarPose(template_x, u[2], 0, 0)),
                      igtlink::packPolyLine(igtlink::kNeedleShape, line),
                      igtlink::packString(igtlink::kStatus, status)});
}

}  // namespace needlelab::ui
