#pragma once

#include <QByteArray>
#include <QString>

#include "phantom/phantom.h"
#include "study/plan_report.h"

namespace needlelab::ui {

/// The plan report as a PDF a clinician can print (A4 landscape), into `pdf`: a header
/// naming the source file, the date, the version and the controller with every setting it
/// ran with, and saying that the figures come from a simulation; the slice with the targets;
/// one table row per target. The caller writes it (with its CSV, atomically). False with a
/// message on failure. Needs a QApplication.
bool planReportPdf(const PlanReport& report, const Phantom& phantom, const QString& source_file,
                   QByteArray* pdf, QString* error);

}  // namespace needlelab::ui
