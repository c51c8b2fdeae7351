// The arrays a Core method reads and writes: a typed pointer and a shape, with no
// Python in sight (bindings.cpp makes them from numpy arrays, buffer.hpp). Each
// algorithm's entry checks the sizes it needs (UVMS_CHECK_ARGUMENT_SIZES, as
// Pinocchio's PINOCCHIO_CHECK_ARGUMENT_SIZE in aba.hxx) and returns kBAD_ARRAY for
// a wrong one, before it reads anything.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <tuple>

#include "codes.hpp"

namespace uvms {

// Up to 3 dimensions; element type T (const: read only).
template <typename T>
struct ArrayView {
  T* data = nullptr;
  int ndim = -1;  // -1: the argument was not a readable array of T
  std::array<std::ptrdiff_t, 3> shape{{0, 0, 0}};

  // The shape is `dims` (-1: any size in that dimension).
  bool is(std::initializer_list<std::ptrdiff_t> dims) const {
    if (ndim != static_cast<int>(dims.size())) return false;
    int k = 0;
    for (std::ptrdiff_t d : dims) {
      if (d >= 0 && shape[k] != d) return false;
      ++k;
    }
    return true;
  }
  std::ptrdiff_t dim(int k) const { return shape[k]; }
  std::ptrdiff_t size() const {
    std::ptrdiff_t n = 1;
    for (int k = 0; k < ndim; ++k) n *= shape[k];
    return ndim >= 0 ? n : 0;
  }
};

using In = ArrayView<const double>;
using Out = ArrayView<double>;
using InInts = ArrayView<const std::int64_t>;
using OutInts = ArrayView<std::int64_t>;
using InBytes = ArrayView<const std::int8_t>;
using OutBytes = ArrayView<std::int8_t>;

// The result of a refused call, for any of the methods' return types (a status, or a
// tuple whose first entry is the status).
struct BadArray {
  operator int() const { return kBAD_ARRAY; }  // NOLINT
  template <typename... Rest>
  operator std::tuple<int, Rest...>() const {  // NOLINT
    return {kBAD_ARRAY, Rest(0)...};
  }
};

}  // namespace uvms

// At an algorithm's entry: return kBAD_ARRAY (or its tuple) unless `sizes_ok`.
#define UVMS_CHECK_ARGUMENT_SIZES(sizes_ok) \
  do {                                      \
    if (!(sizes_ok)) return ::uvms::BadArray{}; \
  } while (0)
