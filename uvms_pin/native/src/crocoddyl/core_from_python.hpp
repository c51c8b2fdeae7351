// The compiled core of a UVMS for the Crocoddyl module: a uvms::Core (core.hpp) rebuilt
// from the same packed arrays as uvms_pin.native.NativeCore gives the nanobind module
// (uvms_pin/native/packing.py, layout.hpp), passed here as a dict of numpy arrays. The
// arrays are read through the buffer protocol once, at construction (never per call).
#pragma once

#include <Python.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/python.hpp>

#include "../core.hpp"

namespace uvms_croc {

namespace bp = boost::python;

// One array of the dict, held (its buffer released on destruction).
class HeldArray {
 public:
  HeldArray(const bp::dict& arrays, const char* name, char format) {
    if (!arrays.has_key(name))
      throw std::invalid_argument(std::string("internal: core array '") + name + "' missing");
    object_ = arrays[name];
    if (PyObject_GetBuffer(object_.ptr(), &buffer_, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) != 0) {
      PyErr_Clear();
      throw std::invalid_argument(std::string("internal: core array '") + name +
                                  "' is not a contiguous buffer");
    }
    held_ = true;
    const std::string f = buffer_.format ? buffer_.format : "B";
    const bool ok = format == 'd' ? (f == "d" || f == "<d" || f == "=d")
                                  : (buffer_.itemsize == 8 && (f == "l" || f == "q" ||
                                                               f == "<l" || f == "<q" ||
                                                               f == "=l" || f == "=q"));
    if (!ok || buffer_.ndim > 3)
      throw std::invalid_argument(std::string("internal: core array '") + name +
                                  "' has format " + f);
  }
  ~HeldArray() {
    if (held_) PyBuffer_Release(&buffer_);
  }
  HeldArray(const HeldArray&) = delete;
  HeldArray& operator=(const HeldArray&) = delete;

  template <typename T>
  uvms::ArrayView<const T> view() const {
    uvms::ArrayView<const T> v;
    v.data = static_cast<const T*>(buffer_.buf);
    v.ndim = buffer_.ndim;
    for (int k = 0; k < buffer_.ndim; ++k) v.shape[k] = buffer_.shape[k];
    return v;
  }

 private:
  bp::object object_;
  Py_buffer buffer_{};
  bool held_ = false;
};

inline bool flag(const bp::dict& arrays, const char* name) {
  if (!arrays.has_key(name))
    throw std::invalid_argument(std::string("internal: core flag '") + name + "' missing");
  return bp::extract<bool>(arrays[name]);
}

// The core of `arrays` (the keyword arguments of uvms_pin.native._core.Core).
inline std::shared_ptr<uvms::Core> core_from_arrays(const bp::dict& arrays) {
  const HeldArray parents(arrays, "parents", 'q'), joint_types(arrays, "joint_types", 'q'),
      axes(arrays, "axes", 'd'), placements(arrays, "placements", 'd'),
      inertias(arrays, "inertias", 'd'), armature(arrays, "armature", 'd'),
      current_W(arrays, "current_W", 'd'), joint_fluid(arrays, "joint_fluid", 'd'),
      strip_start(arrays, "strip_start", 'q'), strips(arrays, "strips", 'd'),
      line_start(arrays, "line_start", 'q'), lines(arrays, "lines", 'd'),
      damping_joint(arrays, "damping_joint", 'q'), damping(arrays, "damping", 'd');
  const uvms::ModelArrays model{parents.view<std::int64_t>(),   joint_types.view<std::int64_t>(),
                                axes.view<double>(),            placements.view<double>(),
                                inertias.view<double>(),        armature.view<double>()};
  const uvms::FluidArrays fluid{{flag(arrays, "added_mass"), flag(arrays, "drag"),
                                 flag(arrays, "buoyancy"), flag(arrays, "gravity")},
                                current_W.view<double>(),
                                joint_fluid.view<double>(),
                                strip_start.view<std::int64_t>(),
                                strips.view<double>(),
                                line_start.view<std::int64_t>(),
                                lines.view<double>(),
                                damping_joint.view<std::int64_t>(),
                                damping.view<double>()};
  return std::make_shared<uvms::Core>(model, fluid);
}

}  // namespace uvms_croc
