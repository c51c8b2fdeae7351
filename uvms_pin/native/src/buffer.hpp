// The buffer-protocol view of the compiled core's array arguments (bindings.cpp,
// bindings_derivatives.cpp): exactly a numpy.ndarray (no subclass), float64 (or
// int64 / int8), C-contiguous, aligned, of the expected shape; anything else is
// not ok() and the method returns kBadArray for the Python layer to handle.
#pragma once

#include <cstdint>
#include <cstring>
#include <initializer_list>

#include <nanobind/nanobind.h>

namespace uvms_bindings {

namespace nb = nanobind;

inline PyObject* g_ndarray_type = nullptr;  // numpy.ndarray, looked up at import (bindings.cpp)

// A buffer of a numpy.ndarray of doubles (or int64 for `integer`, int8 for `bytes`)
// with `dims` (-1: any).
class Buffer {
 public:
  Buffer(nb::handle obj, std::initializer_list<Py_ssize_t> dims, bool writable,
         bool integer = false, bool bytes = false) {
    PyObject* o = obj.ptr();
    if (Py_TYPE(o) != reinterpret_cast<PyTypeObject*>(g_ndarray_type)) return;
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT;
    if (writable) flags |= PyBUF_WRITABLE;
    if (PyObject_GetBuffer(o, &view_, flags) != 0) {
      PyErr_Clear();
      return;
    }
    held_ = true;
    const char* f = view_.format ? view_.format : "B";
    if (*f == '<' || *f == '=' || *f == '@') ++f;
    const bool type_ok =
        bytes ? (view_.itemsize == 1 && std::strcmp(f, "b") == 0)
        : integer ? (view_.itemsize == 8 && (std::strcmp(f, "l") == 0 || std::strcmp(f, "q") == 0))
                  : (view_.itemsize == 8 && std::strcmp(f, "d") == 0);
    if (!type_ok || view_.ndim != static_cast<int>(dims.size())) return;
    int k = 0;
    for (Py_ssize_t d : dims) {
      if (d >= 0 && view_.shape[k] != d) return;
      ++k;
    }
    if (!bytes && reinterpret_cast<std::uintptr_t>(view_.buf) % 8 != 0) return;
    ok_ = true;
  }
  ~Buffer() {
    if (held_) PyBuffer_Release(&view_);
  }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  bool ok() const { return ok_; }
  double* data() const { return static_cast<double*>(view_.buf); }
  std::int64_t* ints() const { return static_cast<std::int64_t*>(view_.buf); }
  std::int8_t* bytes() const { return static_cast<std::int8_t*>(view_.buf); }
  Py_ssize_t dim(int k) const { return view_.shape[k]; }

 private:
  Py_buffer view_{};
  bool held_ = false, ok_ = false;
};

}  // namespace uvms_bindings
