// numpy arrays as the core's ArrayViews (array_view.hpp), for
// bindings.cpp: exactly a numpy.ndarray (no subclass: a masked array's data
// would be read without its mask), float64 (or int64 / int8) in native byte order,
// C-contiguous, aligned (and writeable for a non-const element type), of at most 3
// dimensions; anything else gives a view with ndim -1, and the call returns
// kBAD_ARRAY for the Python layer (uvms_pin/dynamics/fast.py) to convert or refuse.
#pragma once

#include <cstdint>
#include <type_traits>

#include <nanobind/nanobind.h>

// NumPy's C API: one table for the module, imported in bindings.cpp (UVMS_IMPORT_NUMPY)
#define PY_ARRAY_UNIQUE_SYMBOL uvms_core_numpy_api
#ifndef UVMS_IMPORT_NUMPY
#define NO_IMPORT_ARRAY
#endif
#define NPY_NO_DEPRECATED_API NPY_1_19_API_VERSION
#include <numpy/arrayobject.h>

#include "array_view.hpp"

namespace uvms_bindings {

namespace nb = nanobind;

inline PyObject* g_ndarray_type = nullptr;  // numpy.ndarray, looked up at import (bindings.cpp)

// The view of `obj`, read from the array's own fields through NumPy's C API (the type,
// the flags, the shape and the data pointer: a few nanoseconds, where the buffer protocol
// took about 100 ns per array). The caller's reference keeps the array alive during the
// call; as in NumPy's own GIL-releasing loops, an array resized with refcheck=False by
// another thread meanwhile is the user's error.
template <typename T>
uvms::ArrayView<T> read_array(nb::handle obj) {
  using Element = std::remove_const_t<T>;
  constexpr bool writable = !std::is_const_v<T>;
  uvms::ArrayView<T> view;
  PyObject* o = obj.ptr();
  if (Py_TYPE(o) != reinterpret_cast<PyTypeObject*>(g_ndarray_type)) return view;
  PyArrayObject* a = reinterpret_cast<PyArrayObject*>(o);
  const int type = PyArray_TYPE(a);
  bool type_ok;
  if constexpr (std::is_same_v<Element, double>)
    type_ok = type == NPY_DOUBLE;
  else if constexpr (std::is_same_v<Element, std::int64_t>)
    type_ok = (type == NPY_LONG || type == NPY_LONGLONG) && PyArray_ITEMSIZE(a) == 8;
  else
    type_ok = type == NPY_BYTE;
  const int flags = PyArray_FLAGS(a);
  const int needed = NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED |
                     (writable ? NPY_ARRAY_WRITEABLE : 0);
  const int ndim = PyArray_NDIM(a);
  if (!type_ok || (flags & needed) != needed || !PyArray_ISNOTSWAPPED(a) || ndim > 3)
    return view;
  const npy_intp* shape = PyArray_DIMS(a);
  for (int k = 0; k < ndim; ++k) view.shape[k] = static_cast<std::ptrdiff_t>(shape[k]);
  view.data = static_cast<T*>(PyArray_DATA(a));
  view.ndim = ndim;
  return view;
}

}  // namespace uvms_bindings
