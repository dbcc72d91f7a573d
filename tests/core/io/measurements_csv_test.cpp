#include "io/measurements_csv.h"

#include <gtest/gtest.h>

#include "io/phantom_file.h"
#include "support/fixtures.h"

namespace needlelab {
namespace {

Phantom prostate() { return loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json"); }

TEST(MeasurementsCsv, EveryFieldRoundTrips) {
  const MeasurementSet a = testing::everyFieldMeasurements();
  MeasurementSet b = parseMeasurements(measurementsToCsv(a), a.source, prostate().scene);
  EXPECT_EQ(b, a);
}

TEST(MeasurementsCsv, NumbersAreDecimalOnly) {
  const Scene s = prostate().scene;
  for (const char* bad : {"0x10", "1e400", "inf", "+3", "3 4", "1,5"}) {
    EXPECT_THROW((void)parseMeasurements(std::string("depth_mm,y_mm\n") + bad + ",-1\n", "m.csv", s),
                 MeasurementError)
        << bad;
  }
}

TEST(MeasurementsCsv, MalformedFilesNameFileLineAndReason) {
  const Scene s = prostate().scene;
  auto message = [&](const std::string& text) {
    try {
      (void)parseMeasurements(text, "m.csv", s);
    } catch (const MeasurementError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("depth_mm\n30\n").find("m.csv:1: missing column 'y_mm'"), std::string::npos);
  EXPECT_NE(message("depth_mm,y_mm\n30,-1\n40,abc\n").find("m.csv:3: column 'y_mm': 'abc' is not a finite decimal number"),
            std::string::npos)
      << message("depth_mm,y_mm\n30,-1\n40,abc\n");
  EXPECT_NE(message("depth_mm,y_mm\n30,nan\n").find("m.csv:2: column 'y_mm': 'nan' is not a finite decimal number"),
            std::string::npos)
      << message("depth_mm,y_mm\n30,nan\n");
  EXPECT_NE(message("depth_mm,y_mm\n90,-1\n").find("m.csv:2: depth 90"), std::string::npos);
  EXPECT_NE(message("depth_mm,y_mm\n30\n").find("m.csv:2: expected 2 fields"), std::string::npos);
  EXPECT_NE(message("depth_mm,y_mm,colour\n").find("unknown column 'colour'"), std::string::npos);
  EXPECT_NE(message("depth_mm,y_mm\n").find("no measurements"), std::string::npos);
  // Shape points and optional columns parse.
  const MeasurementSet ok =
      parseMeasurements("# comment\ndepth_mm,x_mm,y_mm,insertion,y_entry_mm\n40,20,-0.5,1,0.5\n", "m.csv", s);
  ASSERT_EQ(ok.points.size(), 1u);
  EXPECT_TRUE(ok.points[0].has_x);
  EXPECT_EQ(ok.points[0].insertion, 1);
  EXPECT_DOUBLE_EQ(ok.points[0].y_entry_mm, 0.5);
  EXPECT_NE(message("depth_mm,x_mm,y_mm\n40,50,-0.5\n").find("is not on the needle"), std::string::npos);
}

}  // namespace
}  // namespace needlelab
