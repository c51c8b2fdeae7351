// The view of the compiled core's array arguments (bindings.cpp with bindings_record.hpp,
// bindings_derivatives.cpp, bindings_allocation.cpp): exactly a numpy.ndarray (no
// subclass), float64 (or int64 / int8) in native byte order, C-contiguous, aligned (and
// writeable for an output), of the expected shape; anything else is not ok() and the
// method returns kBadArray for the Python layer to handle.
#pragma once

#include <cstdint>
#include <initializer_list>

#include <nanobind/nanobind.h>

// NumPy's C API: one table for the module, imported in bindings.cpp (UVMS_IMPORT_NUMPY)
#define PY_ARRAY_UNIQUE_SYMBOL uvms_core_numpy_api
#ifndef UVMS_IMPORT_NUMPY
#define NO_IMPORT_ARRAY
#endif
#define NPY_NO_DEPRECATED_API NPY_1_19_API_VERSION
#include <numpy/arrayobject.h>

namespace uvms_bindings {

namespace nb = nanobind;

inline PyObject* g_ndarray_type = nullptr;  // numpy.ndarray, looked up at import (bindings.cpp)

// A view of a numpy.ndarray of doubles (or int64 for `integer`, int8 for `bytes`) with
// `dims` (-1: any), read from the array's own fields through NumPy's C API (the type,
// the flags, the shape and the data pointer: a few nanoseconds, where the buffer protocol
// took about 100 ns per array, more for a new one, whose format string it builds). The
// caller's reference keeps the array alive during the call; as in NumPy's own
// GIL-releasing loops, an array resized with refcheck=False by another thread meanwhile
// is the user's error.
class Buffer {
 public:
  Buffer(nb::handle obj, std::initializer_list<Py_ssize_t> dims, bool writable,
         bool integer = false, bool bytes = false) {
    PyObject* o = obj.ptr();
    if (Py_TYPE(o) != reinterpret_cast<PyTypeObject*>(g_ndarray_type)) return;
    PyArrayObject* a = reinterpret_cast<PyArrayObject*>(o);
    const int type = PyArray_TYPE(a);
    const bool type_ok = bytes     ? type == NPY_BYTE
                         : integer ? ((type == NPY_LONG || type == NPY_LONGLONG) &&
                                      PyArray_ITEMSIZE(a) == 8)
                                   : type == NPY_DOUBLE;
    const int flags = PyArray_FLAGS(a);
    const int needed = NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED |
                       (writable ? NPY_ARRAY_WRITEABLE : 0);
    if (!type_ok || (flags & needed) != needed || !PyArray_ISNOTSWAPPED(a) ||
        PyArray_NDIM(a) != static_cast<int>(dims.size()))
      return;
    const npy_intp* shape = PyArray_DIMS(a);
    int k = 0;
    for (Py_ssize_t d : dims) {
      if (d >= 0 && shape[k] != d) return;
      ++k;
    }
    shape_ = shape;
    data_ = PyArray_DATA(a);
    ok_ = true;
  }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  bool ok() const { return ok_; }
  double* data() const { return static_cast<double*>(data_); }
  std::int64_t* ints() const { return static_cast<std::int64_t*>(data_); }
  std::int8_t* bytes() const { return static_cast<std::int8_t*>(data_); }
  Py_ssize_t dim(int k) const { return static_cast<Py_ssize_t>(shape_[k]); }

 private:
  void* data_ = nullptr;
  const npy_intp* shape_ = nullptr;
  bool ok_ = false;
};

}  // namespace uvms_bindings
