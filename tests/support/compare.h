#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>

namespace needlelab::testing {

/// Compares two matrices entrywise with an absolute tolerance and prints both operands and
/// their difference on failure (in the manner of Drake's CompareMatrices).
template <class A, class B>
::testing::AssertionResult compareMatrices(const Eigen::MatrixBase<A>& a,
                                           const Eigen::MatrixBase<B>& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "size mismatch: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  const Eigen::MatrixXd diff = a.template cast<double>() - b.template cast<double>();
  const double err = diff.cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  Eigen::Index r = 0, c = 0;
  diff.cwiseAbs().maxCoeff(&r, &c);
  std::ostringstream s;
  s << "max |a - b| = " << err << " > tol " << tol << " at (" << r << ", " << c
    << "): a = " << a(r, c) << ", b = " << b(r, c);
  if (a.size() <= 36) {
    const Eigen::IOFormat fmt(8, 0, ", ", "\n", "[", "]");
    s << "\na =\n" << a.format(fmt) << "\nb =\n" << b.format(fmt) << "\na - b =\n"
      << diff.format(fmt);
  }
  return ::testing::AssertionFailure() << s.str();
}

}  // namespace needlelab::testing
