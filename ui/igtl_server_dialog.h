#pragma once

#include <QDialog>
#include <memory>

class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTimer;

namespace needlelab::igtlink {
class FrameStreamer;
}

namespace needlelab::ui {

class Document;
class SimulationPresenter;

/// Tools → OpenIGTLink server: streams what the window shows (the live run's needle, tip,
/// base and template, the targets once, the run's state) to one OpenIGTLink client on
/// 127.0.0.1, such as 3D Slicer (docs/OPENIGTLINK.md). The network is on the streamer's own
/// thread; the window only publishes frames (every 100 ms, when something changed) and polls
/// the state for the light and the client's address. Hardware in the loop is the command
/// line's (`needlelab serve --mode loop`).
class IgtlServerDialog : public QDialog {
  Q_OBJECT

 public:
  IgtlServerDialog(const Document& doc, const SimulationPresenter& sim, QWidget* parent = nullptr);
  ~IgtlServerDialog() override;

  /// Starts listening on the port box's port (0: any free one); false with a message shown.
  bool startServer();
  void stopServer();
  [[nodiscard]] bool serving() const;
  /// The port listened on (0 when stopped).
  [[nodiscard]] int listeningPort() const;
  [[nodiscard]] QSpinBox* portBox() const { return port_; }
  /// "stopped", "listening on 127.0.0.1:18944", "streaming to 127.0.0.1:5432"...
  [[nodiscard]] QString stateText() const;
  /// Publishes the window's state now (the timer does it every 100 ms).
  void publish();

 private:
  void refresh();

  const Document& doc_;
  const SimulationPresenter& sim_;
  std::unique_ptr<igtlink::FrameStreamer> streamer_;
  QSpinBox* port_ = nullptr;
  QComboBox* mode_ = nullptr;
  QPushButton* start_ = nullptr;
  QLabel* light_ = nullptr;
  QLabel* state_ = nullptr;
  QTimer* timer_ = nullptr;
  /// What was published last: (generation, steps, targets' count) to skip unchanged frames.
  long long published_key_ = -1;
  std::size_t published_targets_key_ = 0;
};

}  // namespace needlelab::ui
