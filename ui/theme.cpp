#include "theme.h"

#include <QApplication>
#include <QPalette>
#include <QStyle>
#include <QStyleFactory>

namespace needlelab::ui {

bool isDarkPalette(const QPalette& palette) {
  return palette.color(QPalette::Window).lightness() < palette.color(QPalette::WindowText).lightness();
}

bool darkTheme() {
  const QByteArray theme = qgetenv("NEEDLELAB_THEME").trimmed().toLower();
  if (theme == "dark") return true;
  if (theme == "light") return false;
  return isDarkPalette(QApplication::palette());
}

QPalette darkPalette() {
  QPalette p;
  const QColor window(53, 53, 53), base(35, 35, 35), text(230, 230, 230), disabled(127, 127, 127);
  p.setColor(QPalette::Window, window);
  p.setColor(QPalette::WindowText, text);
  p.setColor(QPalette::Base, base);
  p.setColor(QPalette::AlternateBase, window);
  p.setColor(QPalette::ToolTipBase, QColor(25, 25, 25));
  p.setColor(QPalette::ToolTipText, text);
  p.setColor(QPalette::PlaceholderText, disabled);
  p.setColor(QPalette::Text, text);
  p.setColor(QPalette::Button, window);
  p.setColor(QPalette::ButtonText, text);
  p.setColor(QPalette::BrightText, Qt::red);
  p.setColor(QPalette::Light, QColor(80, 80, 80));
  p.setColor(QPalette::Midlight, QColor(66, 66, 66));
  p.setColor(QPalette::Mid, QColor(45, 45, 45));
  p.setColor(QPalette::Dark, QColor(25, 25, 25));
  p.setColor(QPalette::Shadow, QColor(10, 10, 10));
  p.setColor(QPalette::Link, QColor(100, 160, 255));
  p.setColor(QPalette::LinkVisited, QColor(170, 130, 255));
  p.setColor(QPalette::Highlight, QColor(42, 130, 218));
  p.setColor(QPalette::HighlightedText, Qt::white);
  for (QPalette::ColorRole role : {QPalette::WindowText, QPalette::Text, QPalette::ButtonText}) {
    p.setColor(QPalette::Disabled, role, disabled);
  }
  return p;
}

void applyThemeOverride() {
  const QByteArray theme = qgetenv("NEEDLELAB_THEME").trimmed().toLower();
  const bool dark_now = isDarkPalette(QApplication::palette());
  if ((theme == "dark" && !dark_now) || (theme == "light" && dark_now)) {
    if (QStyle* fusion = QStyleFactory::create("Fusion")) {
      QApplication::setStyle(fusion);
    }
    QApplication::setPalette(theme == "dark" ? darkPalette() : QApplication::style()->standardPalette());
  }
}

}  // namespace needlelab::ui
