# The compiled core of uvms-pin: one C++ library (uvms_pin/native/src, header-only
# templates) and one nanobind module, uvms_pin.native._core. Built by
# scikit-build-core (pyproject.toml) against Pinocchio from the libpinocchio wheel
# and Eigen from cmeel-eigen, which pip installs into the build environment.
cmake_minimum_required(VERSION 3.18...3.31)
project(uvms_pin_core LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.10 COMPONENTS Interpreter Development.Module REQUIRED)

# nanobind and the cmeel prefix (Pinocchio, Eigen, Boost) of the build environment
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_VARIABLE nanobind_ROOT OUTPUT_STRIP_TRAILING_WHITESPACE
                COMMAND_ERROR_IS_FATAL ANY)
execute_process(COMMAND "${Python_EXECUTABLE}" -m cmeel cmake
                OUTPUT_VARIABLE CMEEL_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET COMMAND_ERROR_IS_FATAL ANY)
list(APPEND CMAKE_PREFIX_PATH ${CMEEL_PREFIX})
find_package(nanobind CONFIG REQUIRED)
find_package(pinocchio CONFIG REQUIRED)
# NumPy's C API headers (buffer.hpp reads the arrays' fields; built against NumPy 2 with
# the 1.19 API, so the module runs with the NumPy 1.24+ the package needs)
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import numpy; print(numpy.get_include())"
                OUTPUT_VARIABLE NUMPY_INCLUDE_DIR OUTPUT_STRIP_TRAILING_WHITESPACE
                COMMAND_ERROR_IS_FATAL ANY)

nanobind_add_module(_core NB_STATIC uvms_pin/native/src/bindings.cpp
                    uvms_pin/native/src/core_derivatives.cpp
                    uvms_pin/native/src/core_sensitivities.cpp
                    uvms_pin/native/src/core_constrained.cpp
                    uvms_pin/native/src/law_autodiff.cpp)
# Pinocchio header-only: its include directories and compile definitions, no library
# (the recursions use its joint models, spatial algebra and integrate; the constrained
# step its constraint models, Delassus operator and ADMM, all templates)
target_link_libraries(_core PRIVATE pinocchio::pinocchio_headers)
target_include_directories(_core PRIVATE ${NUMPY_INCLUDE_DIR})
target_link_options(_core PRIVATE -Wl,--as-needed)
target_compile_definitions(_core PRIVATE NDEBUG)
# -fno-math-errno: std::sqrt need not set errno (nothing reads it), so the strip loop
# (laws.hpp) vectorizes; results are the same (IEEE sqrt is correctly rounded either way)
target_compile_options(_core PRIVATE -O3 -g0 -fno-math-errno)

install(TARGETS _core LIBRARY DESTINATION uvms_pin/native)

# The Crocoddyl models of a UVMS (uvms_pin/native/src/crocoddyl): a boost::python module,
# as Crocoddyl's own bindings, built against libcrocoddyl, boost::python (cmeel-boost) and
# the same libpinocchio as the wheels the project runs with (pyproject.toml pins the set);
# its core is the same header-only core as _core's. At run time the libraries are those
# of the cmeel prefix beside the package (site-packages/cmeel.prefix/lib).
find_package(crocoddyl CONFIG REQUIRED)
find_package(eigenpy CONFIG REQUIRED)
set(UVMS_BOOST_PYTHON python${Python_VERSION_MAJOR}${Python_VERSION_MINOR})
set(Boost_USE_DEBUG_RUNTIME OFF)  # the wheels hold release variants only
find_package(Boost CONFIG REQUIRED COMPONENTS ${UVMS_BOOST_PYTHON})
Python_add_library(_crocoddyl MODULE WITH_SOABI uvms_pin/native/src/crocoddyl/module.cpp
                   uvms_pin/native/src/core_derivatives.cpp)
target_link_libraries(_crocoddyl PRIVATE crocoddyl::crocoddyl eigenpy::eigenpy
                      Boost::${UVMS_BOOST_PYTHON})
target_link_options(_crocoddyl PRIVATE -Wl,--as-needed)
target_compile_definitions(_crocoddyl PRIVATE NDEBUG)
target_compile_options(_crocoddyl PRIVATE -O3 -g0 -fno-math-errno)
set_target_properties(_crocoddyl PROPERTIES CXX_VISIBILITY_PRESET hidden
                      INSTALL_RPATH "$ORIGIN/../../cmeel.prefix/lib")
install(TARGETS _crocoddyl LIBRARY DESTINATION uvms_pin/native)

# The bundled URDFs (data, not a Python package: pyproject.toml, [tool.scikit-build]):
# source folder -> folder in the wheel, beside the package that reads them
# (uvms_pin.readers.safe_xml.bundled_urdf_path).
foreach(pair "urdf:uvms_pin/bundled_urdf")
  string(REPLACE ":" ";" parts "${pair}")
  list(GET parts 0 source)
  list(GET parts 1 destination)
  install(DIRECTORY "${source}/" DESTINATION "${destination}"
          FILES_MATCHING PATTERN "*.urdf")
endforeach()
