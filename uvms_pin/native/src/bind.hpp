// The one way the core's functions are bound (bindings.cpp): every ArrayView parameter
// of a Core method (or of a free function) is taken as any Python object and read as a
// numpy array (buffer.hpp; an object that is not a readable array gives a view the
// method's size check refuses: kBAD_ARRAY), every other parameter is converted by
// nanobind, and the method runs with the GIL released.
#pragma once

#include <tuple>
#include <utility>

#include <nanobind/nanobind.h>
#include <nanobind/stl/tuple.h>

#include "buffer.hpp"

namespace uvms_bindings {

template <typename A>
struct PyArg {  // a scalar: as nanobind converts it
  using type = A;
  static A read(A x) { return x; }
};
template <typename T>
struct PyArg<uvms::ArrayView<T>> {  // an array: read from the object
  using type = nb::handle;
  static uvms::ArrayView<T> read(nb::handle h) { return read_array<T>(h); }
};

// cls.def(name, method) with the arrays read, the GIL released during the call.
template <typename Class, typename R, typename... A, typename... Extra>
void def_method(nb::class_<Class>& cls, const char* name, R (Class::*method)(A...),
                const Extra&... extra) {
  cls.def(
      name,
      [method](Class& self, typename PyArg<A>::type... args) -> R {
        std::tuple<A...> in{PyArg<A>::read(args)...};  // braced: read left to right
        nb::gil_scoped_release release;
        return std::apply([&](A&... a) -> R { return (self.*method)(a...); }, in);
      },
      extra...);
}

// m.def(name, function), the same way.
template <typename R, typename... A, typename... Extra>
void def_function(nb::module_& m, const char* name, R (*function)(A...), const Extra&... extra) {
  m.def(
      name,
      [function](typename PyArg<A>::type... args) -> R {
        std::tuple<A...> in{PyArg<A>::read(args)...};
        nb::gil_scoped_release release;
        return std::apply(function, in);
      },
      extra...);
}

}  // namespace uvms_bindings
