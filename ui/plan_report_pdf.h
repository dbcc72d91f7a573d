#pragma once

#include <QString>

#include "phantom/phantom.h"
#include "study/plan_report.h"

namespace needlelab::ui {

/// Writes the plan report as a PDF a clinician can print (A4 landscape): a header naming the
/// source file, the date and the version and saying that the figures come from a
/// simulation; the slice with the targets; one table row per target. Written atomically;
/// false with a message naming the file on failure. Needs a QApplication.
bool writePlanReportPdf(const PlanReport& report, const Phantom& phantom, const QString& source_file,
                        const QString& pdf_file, QString* error);

}  // namespace needlelab::ui
