// numpy <-> flat row-major values, with shapes checked and the failure reported as vic.Error.
#include <algorithm>
#include <sstream>

#include "bindings.hpp"

namespace vic::python {

void invalid_argument(const std::string& message) { throw StatusError(VIC_ERROR_INVALID_ARGUMENT, message); }

namespace {

std::string shape_of(const DoubleArray& array) {
  std::ostringstream out;
  out << "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d) out << (d > 0 ? ", " : "") << array.shape(d);
  out << (array.ndim() == 1 ? ",)" : ")");
  return out.str();
}

}  // namespace

std::vector<double> rows_of(const DoubleArray& array, py::ssize_t cols, const char* what, py::ssize_t n) {
  const bool shape_ok = cols == 0 ? array.ndim() == 1 && (n < 0 || array.shape(0) == n)
                                  : array.ndim() == 2 && array.shape(1) == cols && (n < 0 || array.shape(0) == n);
  if (!shape_ok) {
    std::ostringstream message;
    message << what << " must have shape (" << (n < 0 ? std::string("n") : std::to_string(n));
    message << (cols == 0 ? ",)" : ", " + std::to_string(cols) + ")") << ", got " << shape_of(array);
    invalid_argument(message.str());
  }
  return std::vector<double>(array.data(), array.data() + array.size());
}

py::array_t<double> matrix(const double* values, py::ssize_t rows, py::ssize_t cols) {
  py::array_t<double> out({rows, cols});
  std::copy(values, values + rows * cols, out.mutable_data());
  return out;
}

py::array_t<double> vector(const double* values, py::ssize_t n) {
  py::array_t<double> out(n);
  std::copy(values, values + n, out.mutable_data());
  return out;
}

}  // namespace vic::python
