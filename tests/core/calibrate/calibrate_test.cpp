#include "calibrate/calibrate.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "io/measurements_csv.h"
#include "io/phantom_file.h"
#include "sim/insertion.h"

namespace needlelab {
namespace {

Phantom prostate() { return loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json"); }

/// Tip deflections of a straight insertion of `truth` at the given depths, plus noise.
MeasurementSet synthetic(const Phantom& truth, const std::vector<double>& depths, double noise_mm,
                         unsigned seed) {
  const NeedleModel model(truth.scene);
  Workspace ws = model.makeWorkspace();
  const InsertionTrace trace = traceStraightInsertion(model, depths, 0.0, ws);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_mm);
  std::ostringstream csv;
  csv << "depth_mm,y_mm\n";
  csv.precision(12);
  for (std::size_t i = 0; i < depths.size(); ++i) {
    csv << depths[i] << ',' << trace.tips[i][1] + (noise_mm > 0 ? n(rng) : 0.0) << '\n';
  }
  return parseMeasurements(csv.str(), "synthetic.csv", truth.scene);
}

Phantom withTruth(double bevel, double mu_scale) {
  Phantom p = prostate();
  p.scene.bevel.offset_mm = bevel;
  for (Layer& l : p.scene.tissue.layers) l.mu_pa *= mu_scale;
  return p;
}

const std::vector<double> kDepths = {20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 69};

TEST(Calibrate, RecoversKnownParametersFromExactData) {
  const MeasurementSet data = synthetic(withTruth(-0.45, 1.6), kDepths, 0.0, 1);
  const CalibrationReport r = calibrate(prostate(), data, parseFitList("bevel,mu-scale", prostate().scene));
  ASSERT_TRUE(r.converged) << r.stop_reason;
  ASSERT_EQ(r.parameters.size(), 2u);
  EXPECT_NEAR(r.parameters[0].value, -0.45, 0.01 * 0.45);
  EXPECT_NEAR(r.parameters[1].value, 1.6, 0.01 * 1.6);
  EXPECT_LT(r.rms_after_mm, 1e-4);
  EXPECT_GT(r.rms_before_mm, 0.1);
  EXPECT_TRUE(r.warnings.empty());
  // The calibrated phantom carries the fitted values.
  EXPECT_NEAR(r.calibrated.scene.bevel.offset_mm, r.parameters[0].value, 1e-12);
  EXPECT_NEAR(r.calibrated.scene.tissue.layers[4].mu_pa, 3200.0 * r.parameters[1].value, 1e-6);
}

TEST(Calibrate, NoisyDataRecoverWithinTheReportedUncertainty) {
  const MeasurementSet data = synthetic(withTruth(-0.25, 0.7), kDepths, 0.02, 2024);
  const CalibrationReport r = calibrate(prostate(), data, parseFitList("bevel,mu-scale", prostate().scene));
  ASSERT_TRUE(r.converged) << r.stop_reason;
  EXPECT_NEAR(r.parameters[0].value, -0.25, 3.0 * r.parameters[0].std_error);
  EXPECT_NEAR(r.parameters[1].value, 0.7, 3.0 * r.parameters[1].std_error);
  EXPECT_GT(r.parameters[0].std_error, 0.0);
  EXPECT_NEAR(r.rms_after_mm, 0.02, 0.015);  // about the noise level
}

TEST(Calibrate, ARobustLossIsNotPulledByAGrossOutlier) {
  MeasurementSet data = synthetic(withTruth(-0.45, 1.6), kDepths, 0.02, 7);
  data.points[7].y_mm += 3.0;  // one gross outlier, 3 mm off, at 55 mm
  const auto fit = parseFitList("bevel,mu-scale", prostate().scene);
  auto within2 = [](const CalibrationReport& r) {
    return std::abs(r.parameters[0].value + 0.45) <= 0.02 * 0.45 &&
           std::abs(r.parameters[1].value - 1.6) <= 0.02 * 1.6;
  };
  const CalibrationReport plain = calibrate(prostate(), data, fit);
  ASSERT_TRUE(plain.converged) << plain.stop_reason;
  EXPECT_FALSE(within2(plain)) << plain.parameters[0].value << ", " << plain.parameters[1].value;
  // The criterion: Huber with S = 0.2 mm recovers both within 2 %. Cauchy (which
  // discounts large residuals harder, and the noise with them) within 3 standard errors.
  for (const char* loss : {"huber:0.2", "cauchy:0.2"}) {
    CalibrationOptions o;
    o.loss = parseCalibrationLoss(loss);
    const CalibrationReport robust = calibrate(prostate(), data, fit, o);
    ASSERT_TRUE(robust.converged) << loss << ": " << robust.stop_reason;
    const std::string got = std::string(loss) + ": " + std::to_string(robust.parameters[0].value) + ", " +
                            std::to_string(robust.parameters[1].value) + " (plain " +
                            std::to_string(plain.parameters[0].value) + ", " +
                            std::to_string(plain.parameters[1].value) + ")";
    if (std::string(loss) == "huber:0.2") {
      EXPECT_TRUE(within2(robust)) << got;
    }
    EXPECT_NEAR(robust.parameters[0].value, -0.45, 3.0 * robust.parameters[0].std_error) << got;
    EXPECT_NEAR(robust.parameters[1].value, 1.6, 3.0 * robust.parameters[1].std_error) << got;
    EXPECT_LT(std::abs(robust.parameters[1].value - 1.6), 0.5 * std::abs(plain.parameters[1].value - 1.6)) << got;
    EXPECT_EQ(robust.loss, loss);
    EXPECT_GT(robust.parameters[1].std_error, 0.0);
    // The outlier's residual stays: the fit does not bend to it.
    EXPECT_GT(std::abs(robust.rows[7].simulated_after_mm - robust.rows[7].measured_mm), 2.9) << got;
  }
}

TEST(Calibrate, ProgressShowsThePlainResidualAndACancelKeepsTheBestSoFar) {
  const Phantom p = prostate();
  const MeasurementSet data = loadMeasurements(NEEDLELAB_PHANTOM_DIR "/measurements/paper_deflection.csv", p.scene);
  const auto fit = parseFitList("bevel,mu-scale", p.scene);
  CalibrationOptions o;
  o.loss = parseCalibrationLoss("huber:0.2");
  std::vector<double> rms;
  o.progress = [&](int, double r) {
    rms.push_back(r);
    return true;
  };
  const CalibrationReport full = calibrate(p, data, fit, o);
  ASSERT_TRUE(full.converged) << full.stop_reason;
  ASSERT_FALSE(rms.empty());
  // The residual RMS in mm (this data set has no slope rows), not the Huber cost's.
  EXPECT_NEAR(rms.back(), full.rms_after_mm, 1e-9);
  rms.clear();
  o.progress = [&](int iteration, double r) {
    rms.push_back(r);
    return iteration < 2;
  };
  const CalibrationReport cancelled = calibrate(p, data, fit, o);
  EXPECT_TRUE(cancelled.cancelled);
  EXPECT_FALSE(cancelled.converged);
  EXPECT_EQ(cancelled.stop_reason, "cancelled");
  ASSERT_EQ(rms.size(), 2u);
  // The fit so far, not the start: the calibrated phantom has the second iteration's residual.
  EXPECT_NE(cancelled.parameters[1].value, 1.0);
  EXPECT_NEAR(cancelled.rms_after_mm, rms.back(), 1e-9);
  EXPECT_LT(cancelled.rms_after_mm, cancelled.rms_before_mm);
}

TEST(Calibrate, LossNamesRoundTripAndBadOnesAreRefused) {
  for (const char* name : {"squared", "huber:0.2", "cauchy:1.5", "huber:0.1234567"}) {
    EXPECT_EQ(calibrationLossName(parseCalibrationLoss(name)), name);
  }
  EXPECT_EQ(parseCalibrationLoss("huber:0.2").kind, CalibrationLoss::Kind::kHuber);
  EXPECT_DOUBLE_EQ(parseCalibrationLoss("cauchy:1.5").scale_mm, 1.5);
  for (const char* bad : {"", "huber", "huber:", "huber:0", "huber:-1", "huber:abc", "cauchy:nan", "l1:1", "squared:1"}) {
    EXPECT_THROW((void)parseCalibrationLoss(bad), std::invalid_argument) << bad;
  }
}

TEST(Calibrate, LossScalesHaveARange) {
  // Residuals are deflections in mm: a scale below 1 µm or above 1 m is refused by name.
  for (const char* bad : {"cauchy:1e8", "cauchy:1e10", "cauchy:1e200", "cauchy:1e-6",
                          "cauchy:1e-300", "huber:1e4", "huber:0.0009"}) {
    try {
      (void)parseCalibrationLoss(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("the scale S must lie in [0.001, 1000] mm"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_DOUBLE_EQ(parseCalibrationLoss("cauchy:0.001").scale_mm, 1e-3);
  EXPECT_DOUBLE_EQ(parseCalibrationLoss("huber:1000").scale_mm, 1e3);
}

TEST(Calibrate, AFitWhoseCostIsNotFiniteOrThatCannotLeaveItsStartFails) {
  // Bypassing the parser: Cauchy at 1e8 mm rounds log(1 + r²/S²) to 0, so Ceres "converged"
  // with |cost_change|/cost = 0/0; at 1e-6 mm the gradient (×S²/r²) is below Ceres'
  // tolerance and it "converged" where it started; at 1e-300 mm S² underflows and the cost
  // is NaN. None is a fit.
  const Phantom start = prostate();
  const MeasurementSet data = synthetic(withTruth(-0.45, 1.6), kDepths, 0.0, 1);
  const std::vector<FitParameter> fit = parseFitList("bevel,mu-scale", start.scene);
  CalibrationOptions huge;
  huge.loss = {CalibrationLoss::Kind::kCauchy, 1e8};
  const CalibrationReport a = calibrate(start, data, fit, huge);
  EXPECT_TRUE(a.failed);
  EXPECT_FALSE(a.converged);
  EXPECT_NE(a.stop_reason.find("the loss rounds the cost to 0 although the residuals are not"),
            std::string::npos)
      << a.stop_reason;
  CalibrationOptions small;
  small.loss = {CalibrationLoss::Kind::kCauchy, 1e-6};
  const CalibrationReport s = calibrate(start, data, fit, small);
  EXPECT_TRUE(s.failed);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_NE(s.stop_reason.find("no step was taken from the start, which is not a minimum"),
            std::string::npos)
      << s.stop_reason;
  CalibrationOptions tiny;
  tiny.loss = {CalibrationLoss::Kind::kCauchy, 1e-300};
  const CalibrationReport b = calibrate(start, data, fit, tiny);
  EXPECT_TRUE(b.failed);
  EXPECT_FALSE(b.converged);
  EXPECT_NE(b.stop_reason.find("not a finite number"), std::string::npos) << b.stop_reason;
  // A start that is the minimum (data simulated by the phantom itself) may end without a
  // step: that is a fit.
  const CalibrationReport c = calibrate(start, synthetic(start, kDepths, 0.0, 1), fit);
  EXPECT_FALSE(c.failed) << c.stop_reason;
  EXPECT_TRUE(c.converged) << c.stop_reason;
  // The ends of the range still fit the offset data.
  for (const char* loss : {"cauchy:0.001", "cauchy:1000", "huber:0.001", "huber:1000"}) {
    CalibrationOptions o;
    o.loss = parseCalibrationLoss(loss);
    const CalibrationReport r = calibrate(start, data, fit, o);
    EXPECT_FALSE(r.failed) << loss << ": " << r.stop_reason;
    EXPECT_LT(r.rms_after_mm, 0.1 * r.rms_before_mm) << loss << ": " << r.stop_reason;
  }
}

TEST(Calibrate, ReportsAParameterTheDataCannotSee) {
  // Insertions that stop before the prostate say nothing about its modulus.
  const MeasurementSet data = synthetic(prostate(), {5, 8, 11, 14, 17}, 0.0, 1);
  const CalibrationReport r = calibrate(prostate(), data, parseFitList("bevel,mu:prostate", prostate().scene));
  ASSERT_EQ(r.parameters.size(), 2u);
  EXPECT_TRUE(r.parameters[0].identifiable);
  EXPECT_FALSE(r.parameters[1].identifiable);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("mu:prostate is not identifiable"), std::string::npos);
}

TEST(Calibrate, TheShippedCalibratedPhantomFitsThePaperData) {
  const Phantom defaults = prostate();
  const Phantom calibrated = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate_calibrated.json");
  const MeasurementSet data =
      loadMeasurements(NEEDLELAB_PHANTOM_DIR "/measurements/paper_deflection.csv", defaults.scene);
  ASSERT_EQ(data.points.size(), 10u);
  const Eigen::VectorXd before = calibrationResiduals(defaults, data, 10.0);
  const Eigen::VectorXd after = calibrationResiduals(calibrated, data, 10.0);
  EXPECT_GT(std::sqrt(before.squaredNorm() / 10), 0.5);
  EXPECT_LT(std::sqrt(after.squaredNorm() / 10), 0.02);
}

TEST(Calibrate, FitListErrorsNameTheItem) {
  const Scene s = prostate().scene;
  EXPECT_EQ(parseFitList("bevel,mu:fat,alpha:skin", s).size(), 3u);
  auto message = [&](const std::string& list) {
    try {
      (void)parseFitList(list, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("bevel,stiffness").find("unknown parameter 'stiffness'"), std::string::npos);
  EXPECT_NE(message("mu:liver").find("no layer named 'liver'"), std::string::npos);
  EXPECT_NE(message("bevel,bevel").find("listed twice"), std::string::npos);
}

TEST(Calibrate, ShapeDataAndEntryOffsetsAreSimulated) {
  // Shape points of one insertion at an entry offset: the residuals vanish for the truth.
  const Phantom p = prostate();
  const NeedleModel model(p.scene);
  Workspace ws = model.makeWorkspace();
  const Insertion ins = insertStraight(model, 50.0, 1.5, ws);
  std::ostringstream csv;
  csv.precision(12);
  csv << "depth_mm,x_mm,y_mm,y_entry_mm\n";
  for (double x : {10.0, 25.0, 40.0, 50.0}) {
    csv << 50.0 << ',' << x << ',' << model.deflectionAt(ins.state, x - ins.state.inputs[0])[0] << ",1.5\n";
  }
  const MeasurementSet data = parseMeasurements(csv.str(), "shape.csv", p.scene);
  EXPECT_LT(calibrationResiduals(p, data, 10.0).lpNorm<Eigen::Infinity>(), 1e-9);
}

}  // namespace
}  // namespace needlelab
