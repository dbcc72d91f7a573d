#pragma once

#include <QStringList>
#include <QWidget>
#include <vector>

class QCheckBox;
class QFrame;
class QLabel;
class QLineEdit;
class QToolButton;

namespace needlelab::ui {

/// A choice from one of the registries' lists (controllers, sensors, tissue variations) in
/// one line: what is chosen, comma-separated as the command line takes it, and a button that
/// opens the list: a check box per entry, a small field for an entry's parameter ("mech*S":
/// S, "mu:CV": CV) and an "other" field for what the list does not name. What it gives is the
/// text the free-text field took: the entries in the order they were checked, then the other
/// field's. A problem with the choice (nothing chosen) is shown beside it until it changes.
class PickList : public QWidget {
  Q_OBJECT

 public:
  /// An entry: its text is `before` + the parameter + `after`; no parameter when `param`
  /// (its name, "S") is empty.
  struct Entry {
    QString before, param, after;
    QString hint;   ///< What the parameter may be ("S > 0"), or "".
    QString value;  ///< The parameter's initial value ("" for none).
    QString help;   ///< Its tooltip.
    [[nodiscard]] QString label() const { return before + param + after; }
  };
  /// The controllers, from the controller registry's study names ("mech*S (S > 0)").
  [[nodiscard]] static std::vector<Entry> controllerEntries();
  /// The sensors, from the sensor registry ("gaussian:S[:K]", its first example's values).
  [[nodiscard]] static std::vector<Entry> sensorEntries();
  /// The tissue variations' terms, from the variation registry ("mu:LAYER:CV").
  [[nodiscard]] static std::vector<Entry> variationEntries();

  /// `exclusive`: one entry at most (checking one unchecks the others).
  PickList(std::vector<Entry> entries, bool exclusive, QWidget* parent = nullptr);
  ~PickList() override;

  /// What is chosen, each as the command line names it.
  [[nodiscard]] QStringList chosen() const;
  /// chosen(), comma-separated.
  [[nodiscard]] QString text() const { return chosen().join(","); }
  /// Chooses these (comma-separated): each one the list names is checked (with its
  /// parameter), in this order; the others go to the other field.
  void setText(const QString& comma_separated);

  /// The entry's check box by its label ("mech*S-exact"), or nullptr.
  [[nodiscard]] QCheckBox* checkBox(const QString& label) const;
  /// The parameter field of the entry with this label, or nullptr.
  [[nodiscard]] QLineEdit* parameterField(const QString& label) const;
  [[nodiscard]] QLineEdit* otherField() const { return other_; }
  /// The one-line summary of the choice.
  [[nodiscard]] QLineEdit* summaryField() const { return summary_; }
  [[nodiscard]] QToolButton* openButton() const { return open_; }
  /// Shows the list (as the button does).
  void openList();

  /// What is wrong with the choice, beside it ("" hides it); cleared by the next change.
  void setProblem(const QString& text);
  [[nodiscard]] QString problem() const;
  /// The checked entries whose parameter is empty, as a problem ("mech*S: S is missing"),
  /// or "".
  [[nodiscard]] QString missingParameters() const;

 signals:
  void changed();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  struct Row {
    Entry entry;
    QCheckBox* box = nullptr;
    QLineEdit* param = nullptr;
  };
  void toggled(int row, bool on);
  void update();
  [[nodiscard]] QString valueOf(const Row& r) const;

  std::vector<Row> rows_;
  std::vector<int> order_;  ///< The checked rows, in the order they were checked.
  bool exclusive_ = false;
  bool setting_ = false;  ///< In setText: the boxes' signals do not reorder.
  QLineEdit* summary_ = nullptr;
  QToolButton* open_ = nullptr;
  QLabel* problem_ = nullptr;
  QString problem_text_;
  QFrame* popup_ = nullptr;
  QLineEdit* other_ = nullptr;
};

}  // namespace needlelab::ui
