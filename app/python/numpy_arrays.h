#pragma once

// Vectors and the 3 × 3 Jacobian as NumPy arrays (copies), for the module's records.

#include <pybind11/numpy.h>

#include <Eigen/Core>
#include <vector>

namespace needlelab::python {

inline pybind11::array_t<double> toArray(const std::vector<double>& v) {
  return pybind11::array_t<double>(static_cast<pybind11::ssize_t>(v.size()), v.data());
}

inline pybind11::array_t<double> toArray(const Eigen::Vector3d& v) { return pybind11::array_t<double>(3, v.data()); }

inline pybind11::array_t<double> toArray(const Eigen::Matrix3d& m) {
  pybind11::array_t<double> a({3, 3});
  auto r = a.mutable_unchecked<2>();
  for (pybind11::ssize_t i = 0; i < 3; ++i) {
    for (pybind11::ssize_t j = 0; j < 3; ++j) r(i, j) = m(i, j);
  }
  return a;
}

}  // namespace needlelab::python
