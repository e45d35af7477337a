// Shared pieces of the pybind11 module vic._vic: the Dataset holder with its lock, numpy conversions
// and the functions that add each part of the module. Everything here goes through vic.hpp (the C ABI).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <shared_mutex>
#include <string>
#include <vector>

#include "vic/vic.hpp"

namespace vic::python {

namespace py = pybind11;

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Int64Array = py::array_t<int64_t, py::array::c_style | py::array::forcecast>;
using Int32Array = py::array_t<int32_t, py::array::c_style | py::array::forcecast>;

// A dataset shared between Python threads. Calls that only read it (getters, calibrate, write) take
// the lock shared, calls that change it take it exclusive, so a long call that released the GIL never
// runs beside a change of the same dataset (vic.h: one thread per handle, concurrent const calls).
struct Dataset {
  DatasetHandle handle;
  mutable std::shared_mutex mutex;
};

// Throws vic::StatusError(VIC_ERROR_INVALID_ARGUMENT, message): Python sees vic.Error.
[[noreturn]] void invalid_argument(const std::string& message);

// The array's values, checked to have shape (n, cols) (cols = 0: a vector of n); `what` names the
// argument in the message. n is that of the first array checked when given (>= 0).
std::vector<double> rows_of(const DoubleArray& array, py::ssize_t cols, const char* what, py::ssize_t n = -1);

// numpy arrays that own a copy of the values.
py::array_t<double> matrix(const double* values, py::ssize_t rows, py::ssize_t cols);
py::array_t<double> vector(const double* values, py::ssize_t n);

template <size_t N>
py::array_t<double> vector(const std::array<double, N>& values) {
  return vector(values.data(), static_cast<py::ssize_t>(N));
}

// The module's parts (dataset.cpp, result.cpp, run.cpp).
void bind_dataset(py::module_& m);
void bind_result(py::module_& m);
void bind_run(py::module_& m);

}  // namespace vic::python
