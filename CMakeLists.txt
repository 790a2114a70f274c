cmake_minimum_required(VERSION 3.18)
project(hydrolink LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Python module when built by scikit-build-core (pip install .); C++ tests otherwise.
if(SKBUILD)
  set(_hl_default_python ON)
  set(_hl_default_tests OFF)
else()
  set(_hl_default_python OFF)
  set(_hl_default_tests ON)
endif()
option(HYDROLINK_PYTHON "Build the pybind11 module hydrolink._core" ${_hl_default_python})
option(HYDROLINK_TESTS "Build the C++ tests (ctest)" ${_hl_default_tests})
option(HYDROLINK_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
# The FMU library (cpp/fmi/, docs/fmi.md): built with the package, whose hl.export_fmu zips it.
option(HYDROLINK_FMU "Build the FMI 2.0/3.0 library hydrolink_fmu (needs the fmpy wheel's headers)" ${_hl_default_python})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(SUNDIALS 6.0 REQUIRED COMPONENTS arkode cvode nvecserial sunlinsoldense sunmatrixdense sunnonlinsolfixedpoint)

if(HYDROLINK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The core, one folder per concept (headers mirrored under cpp/include/hydrolink/):
# core/ parameters, errors, threads; hydraulics/ netlist, both networks, orifice, pipe, fluid;
# dampers/; inputs/ road and acceleration inputs; vehicles/; solvers/ steppers; runs/ drivers.
set(HYDROLINK_SOURCES)
set(HYDROLINK_CORE_SOURCES
  cpp/src/core/params.cpp
  cpp/src/core/pchip.cpp
)
list(APPEND HYDROLINK_SOURCES ${HYDROLINK_CORE_SOURCES})
set(HYDROLINK_HYDRAULICS_SOURCES
  cpp/src/hydraulics/circuit.cpp
  cpp/src/hydraulics/compressible_network.cpp
  cpp/src/hydraulics/incompressible_network.cpp
  cpp/src/hydraulics/network_topology.cpp
)
list(APPEND HYDROLINK_SOURCES ${HYDROLINK_HYDRAULICS_SOURCES})
set(HYDROLINK_DAMPERS_SOURCES
  cpp/src/dampers/damper_spec.cpp
  cpp/src/dampers/multistage_damper.cpp
  cpp/src/dampers/table_damper.cpp
)
list(APPEND HYDROLINK_SOURCES ${HYDROLINK_DAMPERS_SOURCES})
set(HYDROLINK_INPUTS_SOURCES
  cpp/src/inputs/excitation.cpp
  cpp/src/inputs/half_sine.cpp
  cpp/src/inputs/harmonic.cpp
  cpp/src/inputs/lane_change.cpp
  cpp/src/inputs/rounded_step.cpp
  cpp/src/inputs/sampled.cpp
)
list(APPEND HYDROLINK_SOURCES ${HYDROLINK_INPUTS_SOURCES})
# The thesis presets (preset("IC-3"), the C++ tests' vehicles) are the vehicle files the
# Python package ships, the one source of their numbers: cpp/tools/generate_presets.py
# turns them into the table behind preset() (preset_table.hpp), in the build tree. Any
# Python >= 3.11 (tomllib) runs it: scikit-build-core's own, or -DPython_EXECUTABLE=...
find_package(Python COMPONENTS Interpreter REQUIRED)
set(HYDROLINK_PRESET_FILES)
foreach(p unconnected anti-roll-bar IC-1 IC-2 IC-3)  # the order of preset_names()
  list(APPEND HYDROLINK_PRESET_FILES ${CMAKE_CURRENT_SOURCE_DIR}/python/hydrolink/vehicles/${p}.toml)
endforeach()
set(HYDROLINK_PRESET_HEADERS  # the structs whose fields the files' keys name
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include/hydrolink/core/params.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include/hydrolink/hydraulics/compressible_params.hpp)
set(HYDROLINK_PRESET_TABLE ${CMAKE_CURRENT_BINARY_DIR}/generated/preset_table.cpp)
add_custom_command(
  OUTPUT ${HYDROLINK_PRESET_TABLE}
  COMMAND "${Python_EXECUTABLE}" ${CMAKE_CURRENT_SOURCE_DIR}/cpp/tools/generate_presets.py
          ${HYDROLINK_PRESET_TABLE} ${HYDROLINK_PRESET_HEADERS} -- ${HYDROLINK_PRESET_FILES}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/tools/generate_presets.py ${HYDROLINK_PRESET_FILES} ${HYDROLINK_PRESET_HEADERS}
  COMMENT "Generating the C++ presets from python/hydrolink/vehicles/*.toml"
  VERBATIM)
set(HYDROLINK_VEHICLES_SOURCES
  cpp/src/vehicles/full_vehicle.cpp
  cpp/src/vehicles/full_vehicle_presets.cpp
  cpp/src/vehicles/presets.cpp
  ${HYDROLINK_PRESET_TABLE}
  cpp/src/vehicles/vehicle.cpp
  cpp/src/vehicles/vehicle_model.cpp
)
list(APPEND HYDROLINK_SOURCES ${HYDROLINK_VEHICLES_SOURCES})
set(HYDROLINK_SOLVERS_SOURCES
  cpp/src/solvers/arkode_dirk.cpp
  cpp/src/solvers/integrator.cpp
  cpp/src/solvers/one_step_method.cpp
  cpp/src/solvers/rosenbrock.cpp
  cpp/src/solvers/runge_kutta.cpp
  cpp/src/solvers/tsitouras.cpp
  cpp/src/solvers/stepper.cpp
  cpp/src/solvers/sundials_stepper.cpp
)
list(APPEND HYDROLINK_SOURCES ${HYDROLINK_SOLVERS_SOURCES})
set(HYDROLINK_RUNS_SOURCES
  cpp/src/runs/batch.cpp
  cpp/src/runs/derived_outputs.cpp
  cpp/src/runs/frequency_response.cpp
  cpp/src/runs/grid_run.cpp
  cpp/src/runs/simulate.cpp
  cpp/src/runs/vehicle_system.cpp
)
list(APPEND HYDROLINK_SOURCES ${HYDROLINK_RUNS_SOURCES})
# Compiled once: the static core (the module, the tests) and the FMU library take the same objects.
add_library(hydrolink_objects OBJECT ${HYDROLINK_SOURCES})
target_include_directories(hydrolink_objects PUBLIC cpp/include)
target_compile_options(hydrolink_objects PRIVATE -Wall -Wextra)
target_link_libraries(hydrolink_objects PUBLIC Eigen3::Eigen Threads::Threads SUNDIALS::cvode)
add_library(hydrolink_core STATIC $<TARGET_OBJECTS:hydrolink_objects>)
target_include_directories(hydrolink_core PUBLIC cpp/include)
target_link_libraries(hydrolink_core PUBLIC Eigen3::Eigen Threads::Threads
  SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense
  SUNDIALS::sunnonlinsolfixedpoint)

if(HYDROLINK_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                    OUTPUT_VARIABLE pybind11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
    find_package(pybind11 CONFIG REQUIRED)
  endif()
  pybind11_add_module(_core MODULE
    cpp/bindings/module.cpp
    cpp/bindings/register_model.cpp
    cpp/bindings/register_excitation.cpp
    cpp/bindings/register_simulate.cpp
    cpp/bindings/register_full_vehicle.cpp)
  target_link_libraries(_core PRIVATE hydrolink_core)
  install(TARGETS _core DESTINATION hydrolink)
endif()

if(HYDROLINK_FMU)
  # The FMI headers come from the fmpy wheel (fmpy/c-code), found through the interpreter.
  find_package(Python COMPONENTS Interpreter REQUIRED)
  execute_process(COMMAND "${Python_EXECUTABLE}" -c
                  "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))"
                  OUTPUT_VARIABLE HYDROLINK_FMI_HEADERS OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _fmpy_rc)
  if(NOT _fmpy_rc EQUAL 0 OR NOT EXISTS "${HYDROLINK_FMI_HEADERS}/fmi2Functions.h")
    message(FATAL_ERROR "HYDROLINK_FMU: the FMI headers of the fmpy wheel were not found with ${Python_EXECUTABLE} "
                        "(pip install fmpy, or -DHYDROLINK_FMU=OFF)")
  endif()
  # One shared library for every FMU (FMI 2.0 and 3.0, co-simulation and model exchange):
  # SUNDIALS linked statically (PIC archives) so the FMU needs only the C/C++ runtime;
  # only the fmi2*/fmi3* symbols exported (exports.map).
  add_library(hydrolink_fmu SHARED
    cpp/fmi/communication_input.hpp
    cpp/fmi/fmi2_functions.cpp
    cpp/fmi/fmi3_functions.cpp
    cpp/fmi/fmu_state.cpp
    cpp/fmi/instance.cpp
    cpp/fmi/parameter_file.cpp
    cpp/fmi/resource_location.cpp
    $<TARGET_OBJECTS:hydrolink_objects>)
  target_include_directories(hydrolink_fmu PRIVATE cpp/include cpp/fmi "${HYDROLINK_FMI_HEADERS}")
  target_compile_options(hydrolink_fmu PRIVATE -Wall -Wextra -fvisibility=hidden)
  target_link_libraries(hydrolink_fmu PRIVATE Eigen3::Eigen Threads::Threads
    SUNDIALS::arkode_static SUNDIALS::cvode_static SUNDIALS::nvecserial_static SUNDIALS::sunlinsoldense_static
    SUNDIALS::sunmatrixdense_static SUNDIALS::sunnonlinsolfixedpoint_static)
  target_link_options(hydrolink_fmu PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cpp/fmi/exports.map"
    -Wl,--no-undefined -Wl,--exclude-libs,ALL)
  set_target_properties(hydrolink_fmu PROPERTIES LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/fmi/exports.map")
  if(SKBUILD)
    install(TARGETS hydrolink_fmu LIBRARY DESTINATION hydrolink/fmi)
  else()
    # The entry points alone, for make valgrind (tests/fmi/fmu_smoke.cpp).
    add_executable(fmu_smoke tests/fmi/fmu_smoke.cpp)
    target_include_directories(fmu_smoke PRIVATE "${HYDROLINK_FMI_HEADERS}")
    target_link_libraries(fmu_smoke PRIVATE hydrolink_fmu)
  endif()
endif()

if(HYDROLINK_TESTS)
  enable_testing()
  foreach(t test_equilibrium test_dynamics test_excitation test_errors test_failures test_frequency_response test_damper test_compressible test_full_vehicle test_runge_kutta test_stiff_steppers test_allocations test_contact test_table_damper)
    add_executable(${t} tests/cpp/${t}.cpp)
    target_link_libraries(${t} PRIVATE hydrolink_core)
    add_test(NAME ${t} COMMAND ${t})
  endforeach()
  # Not a test: the step-by-step CVODE probe behind docs/performance.md's "What bounds the
  # stiff step" (benchmarks/stiff_step_probe.py runs it).
  add_executable(stiff_step_probe benchmarks/probes/stiff_step_probe.cpp)
  target_link_libraries(stiff_step_probe PRIVATE hydrolink_core)
endif()
