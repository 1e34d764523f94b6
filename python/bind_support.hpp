// What the `alm` module's bindings share: NumPy arguments checked and converted, parameters
// given as Python values, the lock that makes a learner safe for Python threads, and Jacobians
// as arrays. Private to python/.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <mutex>
#include <shared_mutex>
#include <span>
#include <sstream>
#include <string>
#include <vector>

namespace alm::python {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// NumPy arrays and sequences of real numbers (bool, int, float) as C-contiguous doubles. Complex
// numbers, strings and objects are refused: a forced cast would drop imaginary parts and parse
// strings.
inline Array real_array(const py::handle& o, const char* name) {
  py::array a = py::array::ensure(o);
  if (!a) throw py::value_error(std::string(name) + " must be an array of numbers");
  const char kind = a.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f') {
    throw py::value_error(std::string(name) + " must hold real numbers (got dtype " + py::str(a.dtype()).cast<std::string>() + ")");
  }
  return Array::ensure(a);
}

inline std::string as_param_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "1" : "0";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) {
    double d = 0;
    try {
      d = v.cast<double>();
    } catch (...) {  // an int beyond a double's range: cast_error or OverflowError
      throw py::value_error(py::repr(v).cast<std::string>().substr(0, 40) + " is not a number a double can hold");
    }
    std::ostringstream o;
    o.precision(17);
    o << d;
    return o.str();
  }
  // sequences and arrays of real numbers
  const Array a = real_array(v, "a parameter value");
  std::ostringstream o;
  o.precision(17);
  for (py::ssize_t i = 0; i < a.size(); ++i) o << (i ? "," : "") << a.data()[i];
  return o.str();
}

// A 1-D view of exactly n doubles, or ValueError naming the argument.
inline std::span<const double> vector_arg(const Array& a, int n, const char* name) {
  if (a.ndim() != 1 || a.shape(0) != n) {
    throw py::value_error(std::string(name) + " must have shape (" + std::to_string(n) + ",), got " + std::to_string(a.ndim()) + "-D with " +
                          std::to_string(a.size()) + " entries");
  }
  return {a.data(), static_cast<std::size_t>(n)};
}

inline void matrix_arg(const Array& a, int cols, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != cols) {
    throw py::value_error(std::string(name) + " must have shape (N, " + std::to_string(cols) + ")");
  }
}

// The model behind a reader-writer lock. The C++ contract (alm/lwpr.hpp) is that const calls may
// run at once and update() needs exclusive access; Python threads reach the model at the same
// time because the batch calls release the GIL. So every call takes the lock, with the GIL
// released while it waits and works (no Python object is touched then), and builds its Python
// results afterwards: updates exclude everything, predictions and inspection share.
// f() under the shared (reading) or exclusive (writing) lock, with the GIL released meanwhile;
// exceptions pass through once the GIL is held again. The base of both learners' classes.
class Locked {
 protected:
  template <class F>
  auto reading(F&& f) const {
    py::gil_scoped_release release;
    std::shared_lock lock(mu_);
    return f();
  }
  template <class F>
  auto writing(F&& f) {
    py::gil_scoped_release release;
    std::unique_lock lock(mu_);
    return f();
  }
  // Every entry of a batch finite, or ValueError naming the first bad row.
  static void check_rows(const Array& A, std::size_t cols, const char* name) {
    for (py::ssize_t i = 0; i < A.size(); ++i)
      if (!std::isfinite(A.data()[i])) throw py::value_error(std::string(name) + " row " + std::to_string(static_cast<std::size_t>(i) / cols) + " is not finite");
  }
  // A batch's rows, all checked before the model is touched: X (n, N) and, to learn, Y (n, M),
  // where a single input or output column may also come as (n,). ValueError naming the
  // argument or the first row that is not finite.
  struct Batch {
    Array X, Y;
    std::size_t n = 0, N = 0, M = 0;
  };
  static Batch batch(const py::object& X_in, const py::object* Y_in, int n_in, int n_out) {
    Batch b;
    b.X = real_array(X_in, "X");
    b.N = static_cast<std::size_t>(n_in);
    b.M = static_cast<std::size_t>(n_out);
    if (Y_in) {
      b.Y = real_array(*Y_in, "Y");
      if (b.X.ndim() == 1 && n_in == 1) b.X = Array(std::vector<py::ssize_t>{b.X.shape(0), 1}, b.X.data());  // one input: (n,) will do
      if (b.Y.ndim() == 1 && n_out == 1) b.Y = Array(std::vector<py::ssize_t>{b.Y.shape(0), 1}, b.Y.data());  // one output: (n,) will do
    }
    matrix_arg(b.X, n_in, "X");
    if (Y_in) {
      matrix_arg(b.Y, n_out, "Y");
      if (b.X.shape(0) != b.Y.shape(0)) throw py::value_error("X and Y must have the same number of rows");
    }
    b.n = static_cast<std::size_t>(b.X.shape(0));
    check_rows(b.X, b.N, "X");
    if (Y_in) check_rows(b.Y, b.M, "Y");
    return b;
  }

 private:
  mutable std::shared_mutex mu_;
};

// (y, J) or (y, J, conf, J_conf) for Python, the Jacobians (M x N, stored column by column as
// both learners give them) as (M, N) arrays.
inline py::tuple jacobian_tuple(const std::vector<double>& y, const std::vector<double>& J, const std::vector<double>& c,
                         const std::vector<double>& Jc, std::size_t M, std::size_t N, bool with_conf) {
  auto mat = [&](const std::vector<double>& colmajor) {
    py::array_t<double> a({static_cast<py::ssize_t>(M), static_cast<py::ssize_t>(N)});
    for (std::size_t i = 0; i < M; ++i)
      for (std::size_t j = 0; j < N; ++j) a.mutable_at(i, j) = colmajor[i + j * M];
    return a;
  };
  py::array_t<double> ya(static_cast<py::ssize_t>(M), y.data());
  if (!with_conf) return py::make_tuple(ya, mat(J));
  return py::make_tuple(ya, mat(J), py::array_t<double>(static_cast<py::ssize_t>(M), c.data()), mat(Jc));
}

/// The module's parts (learners.cpp, runs.cpp).
void bind_learners(py::module_& m);
void bind_runs(py::module_& m);

}  // namespace alm::python
