cmake_minimum_required(VERSION 3.21)
project(eou VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests are on when eou is the top-level project, off when it is added with add_subdirectory().
option(EOU_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(BUILD_SHARED_LIBS "Build libeou as a shared library" OFF)
option(EOU_BUILD_BENCH "Build the Google Benchmark programs" OFF)
set(EOU_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")

# Dependencies: Debian packages only (scripts/setup installs them). No downloads.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)   # SHA-256 of model_hash.cpp
find_package(Boost 1.74 REQUIRED)                           # Boost.Math, header only
find_package(PROJ REQUIRED CONFIG)                          # grid convergence (grid_convergence.cpp)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_library(eou_warnings INTERFACE)
target_compile_options(eou_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(EOU_SANITIZE)
  add_compile_options(-fsanitize=${EOU_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${EOU_SANITIZE})
endif()
option(EOU_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; see scripts/fuzz)" OFF)
if(EOU_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# Results must not depend on the build type (scripts/compare-builds): no FMA contraction.
add_compile_options(-ffp-contract=off)

# ---- The library (eou::core): one file per line, alphabetical -------------------------------
set(EOU_CORE_SOURCES
  src/eou/allan.cpp
  src/eou/batch.cpp
  src/eou/calibrate.cpp
  src/eou/clearance.cpp
  src/eou/compare.cpp
  src/eou/datasheet.cpp
  src/eou/ekf_result.cpp
  src/eou/ekf_sim.cpp
  src/eou/ellipsoid.cpp
  src/eou/error.cpp
  src/eou/filtered_azimuth.cpp
  src/eou/formula.cpp
  src/eou/fusion.cpp
  src/eou/geomag.cpp
  src/eou/grid_convergence.cpp
  src/eou/huge_pages.cpp
  src/eou/inclinometer.cpp
  src/eou/io/atomic_file.cpp
  src/eou/io/binary_log.cpp
  src/eou/io/clearance_inputs.cpp
  src/eou/io/clearance_shards.cpp
  src/eou/io/compass_ipm.cpp
  src/eou/io/csv_tokenizer.cpp
  src/eou/io/datasheet_yaml.cpp
  src/eou/io/ekf_scenario.cpp
  src/eou/io/geomag_cof.cpp
  src/eou/io/inclinometer.cpp
  src/eou/io/ipm_yaml.cpp
  src/eou/io/ipm_yaml_writer.cpp
  src/eou/io/iscwsa_json.cpp
  src/eou/io/overlap_inputs.cpp
  src/eou/io/program_yaml.cpp
  src/eou/io/raw_survey_csv.cpp
  src/eou/io/report_doc.cpp
  src/eou/io/sensor_log.cpp
  src/eou/io/station_table.cpp
  src/eou/io/survey_csv.cpp
  src/eou/io/table.cpp
  src/eou/io/wmm2025_cof.cpp
  src/eou/io/yaml_document.cpp
  src/eou/kalman.cpp
  src/eou/leg_runner.cpp
  src/eou/magnetic_reference.cpp
  src/eou/model_check.cpp
  src/eou/model_hash.cpp
  src/eou/overlap.cpp
  src/eou/parameter_check.cpp
  src/eou/propagate.cpp
  src/eou/propagate_kernels.cpp
  src/eou/propagate_plan.cpp
  src/eou/propagate_weights.cpp
  src/eou/raw_survey.cpp
  src/eou/report.cpp
  src/eou/run.cpp
  src/eou/sidetrack.cpp
  src/eou/station_row.cpp
  src/eou/survey.cpp
  src/eou/svg_plot.cpp
  src/eou/tolerance.cpp
  src/eou/units.cpp
  src/eou/validity.cpp
  src/eou/weighting.cpp
  src/eou/well.cpp
)
# Headers a consumer never includes (helpers of the .cpp files); not installed.
set(EOU_INTERNAL_HEADERS
  io/csv_tokenizer.hpp
  io/model_terms.hpp
  io/text.hpp
  leg_runner.hpp
  propagate_impl.hpp
)

# The lists above are explicit; a .cpp that exists but is listed nowhere is a configure error
# (a file added on a branch and forgotten in a merge would otherwise silently not be built).
function(eou_check_listed pattern)
  file(GLOB_RECURSE found RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/${pattern})
  foreach(f ${found})
    if(NOT f IN_LIST EOU_CORE_SOURCES AND NOT f IN_LIST EOU_CLI_SOURCES
       AND NOT f IN_LIST EOU_TEST_SOURCES AND NOT f STREQUAL "src/cli/main.cpp")
      message(FATAL_ERROR "${f} is not in a source list of CMakeLists.txt")
    endif()
  endforeach()
endfunction()

add_library(eou_core ${EOU_CORE_SOURCES})
add_library(eou::core ALIAS eou_core)
# Installed as libeou.{a,so}, imported by consumers as eou::core (find_package(eou)).
# Position-independent even when static, so it links into a consumer's shared library.
set_target_properties(eou_core PROPERTIES OUTPUT_NAME eou EXPORT_NAME core
  POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(eou_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(eou_core PUBLIC EOU_VERSION="${PROJECT_VERSION}")
# Header-only private dependencies are build-interface only, so an installed static libeou does
# not make its consumers find them.
target_link_libraries(eou_core
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp PkgConfig::MUPARSER PkgConfig::NETTLE PROJ::proj Threads::Threads
          $<BUILD_INTERFACE:eou_warnings>
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          $<BUILD_INTERFACE:Boost::headers>)

# ---- The command-line program: one file per line, alphabetical ------------------------------
set(EOU_CLI_SOURCES
  src/cli/app.cpp
  src/cli/batch_driver.cpp
  src/cli/clearance_options.cpp
  src/cli/cmd_allan.cpp
  src/cli/cmd_batch.cpp
  src/cli/cmd_calibrate.cpp
  src/cli/cmd_clearance.cpp
  src/cli/cmd_compare.cpp
  src/cli/cmd_ekf.cpp
  src/cli/cmd_magref.cpp
  src/cli/cmd_model.cpp
  src/cli/cmd_model_datasheet.cpp
  src/cli/cmd_model_tools.cpp
  src/cli/cmd_overlap.cpp
  src/cli/cmd_report.cpp
  src/cli/cmd_run.cpp
  src/cli/cmd_survey.cpp
  src/cli/follow.cpp
  src/cli/magnetic_options.cpp
  src/cli/memory_limit.cpp
  src/cli/option_range.cpp
  src/cli/overlap_io.cpp
  src/cli/parallel.cpp
  src/cli/process.cpp
  src/cli/program_options.cpp
  src/cli/progress.cpp
  src/cli/tolerance_options.cpp
  src/cli/well_options.cpp
)
# Always static: the CLI's own code, linked into the eou binary and the unit tests.
eou_check_listed("src/*.cpp")
add_library(eou_cli_lib STATIC ${EOU_CLI_SOURCES})
target_link_libraries(eou_cli_lib PUBLIC eou_core CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads PRIVATE eou_warnings)
add_executable(eou_cli src/cli/main.cpp)
set_target_properties(eou_cli PROPERTIES OUTPUT_NAME eou)
target_link_libraries(eou_cli PRIVATE eou_cli_lib eou_warnings)
# Convenience target name used in the docs.
add_custom_target(eou DEPENDS eou_cli)

# ---- Install and package: find_package(eou) gives eou::core ---------------------------------
install(TARGETS eou_core EXPORT eou-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS eou_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(eou_header_excludes)
foreach(h ${EOU_INTERNAL_HEADERS})
  list(APPEND eou_header_excludes REGEX "/eou/${h}$" EXCLUDE)
endforeach()
install(DIRECTORY src/eou DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp" ${eou_header_excludes})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/eou/models)
set(EOU_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/eou)
install(EXPORT eou-targets NAMESPACE eou:: DESTINATION ${EOU_CMAKE_DIR})
configure_package_config_file(cmake/eou-config.cmake.in ${PROJECT_BINARY_DIR}/eou-config.cmake
  INSTALL_DESTINATION ${EOU_CMAKE_DIR})
# 0.x: a minor version may break the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/eou-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/eou-config.cmake ${PROJECT_BINARY_DIR}/eou-config-version.cmake
  DESTINATION ${EOU_CMAKE_DIR})

# ---- Tests: one file per line, alphabetical --------------------------------------------------
if(EOU_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(EOU_TEST_SOURCES
    tests/unit/allan_test.cpp
    tests/unit/batch_test.cpp
    tests/unit/calibrate_test.cpp
    tests/unit/clearance_inputs_test.cpp
    tests/unit/clearance_test.cpp
    tests/unit/cli_golden_test.cpp
    tests/unit/compare_test.cpp
    tests/unit/compass_ipm_test.cpp
    tests/unit/csv_tokenizer_test.cpp
    tests/unit/datasheet_test.cpp
    tests/unit/determinism_test.cpp
    tests/unit/edge_cases_test.cpp
    tests/unit/ekf_sim_test.cpp
    tests/unit/exit_code_test.cpp
    tests/unit/facade_test.cpp
    tests/unit/filtered_azimuth_test.cpp
    tests/unit/follow_test.cpp
    tests/unit/formula_test.cpp
    tests/unit/fusion_test.cpp
    tests/unit/fuzz_regression_test.cpp
    tests/unit/geomag_test.cpp
    tests/unit/grid_convergence_test.cpp
    tests/unit/gyro_published_test.cpp
    tests/unit/gyro_spe90408_test.cpp
    tests/unit/gyro_test.cpp
    tests/unit/inclinometer_test.cpp
    tests/unit/iscwsa_conformance_test.cpp
    tests/unit/iscwsa_json_test.cpp
    tests/unit/kalman_test.cpp
    tests/unit/known_answer_test.cpp
    tests/unit/memory_limit_test.cpp
    tests/unit/option_range_test.cpp
    tests/unit/model_check_test.cpp
    tests/unit/model_roundtrip_test.cpp
    tests/unit/output_targets_test.cpp
    tests/unit/overlap_test.cpp
    tests/unit/program_test.cpp
    tests/unit/propagate_test.cpp
    tests/unit/raw_survey_test.cpp
    tests/unit/repo_hygiene_test.cpp
    tests/unit/report_browser_test.cpp
    tests/unit/report_test.cpp
    tests/unit/shipped_models_test.cpp
    tests/unit/signals_test.cpp
    tests/unit/streaming_test.cpp
    tests/unit/survey_test.cpp
    tests/unit/suspicious_input_test.cpp
    tests/unit/table_test.cpp
    tests/unit/test_util.cpp
    tests/unit/tolerance_test.cpp
    tests/unit/units_test.cpp
    tests/unit/validity_test.cpp
    tests/unit/yaml_document_test.cpp
  )
  eou_check_listed("tests/unit/*.cpp")
  add_executable(eou_tests ${EOU_TEST_SOURCES})
  target_link_libraries(eou_tests PRIVATE eou_cli_lib GTest::gtest GTest::gtest_main eou_warnings)
  target_compile_definitions(eou_tests PRIVATE
    EOU_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EOU_BINARY="$<TARGET_FILE:eou_cli>")
  add_dependencies(eou_tests eou_cli)
  gtest_discover_tests(eou_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

  # Not in sanitizer builds: the installed static library is instrumented and a plain consumer
  # cannot link it; the Release suite checks the packaging.
  if(NOT EOU_SANITIZE)
    # Installs this build into a temporary prefix, then configures, builds and runs the small
    # project in tests/consumer against it with find_package(eou) (same compiler and generator).
    add_test(NAME consumer.find_package
      COMMAND ${CMAKE_COMMAND}
        -DEOU_BUILD_DIR=${PROJECT_BINARY_DIR}
        -DEOU_SOURCE_DIR=${PROJECT_SOURCE_DIR}
        -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-test
        -DCXX=${CMAKE_CXX_COMPILER}
        -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
        -DGENERATOR=${CMAKE_GENERATOR}
        -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
        -P ${PROJECT_SOURCE_DIR}/tests/consumer/run_test.cmake)
    set_tests_properties(consumer.find_package PROPERTIES TIMEOUT 300)
  endif()
endif()

if(EOU_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  set(EOU_BENCH_SOURCES
    tests/bench/bench_allan.cpp
    tests/bench/bench_compare.cpp
    tests/bench/bench_ekf.cpp
    tests/bench/bench_engine.cpp
    tests/bench/bench_readers.cpp
  )
  foreach(src ${EOU_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE eou_cli_lib benchmark::benchmark eou_warnings)
    target_compile_definitions(${name} PRIVATE EOU_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

# ---- Python module `eou` (pybind11; python/eou_module.cpp, README "Python") ------------------
# Built into build/python/, importable with PYTHONPATH=build/python. Pick the interpreter with
# -DPython3_EXECUTABLE=... (scripts/setup chooses one that imports numpy).
option(EOU_BUILD_PYTHON "Build the Python module eou (needs python3-dev and pybind11-dev)" OFF)
if(EOU_BUILD_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(eou_python MODULE python/eou_module.cpp)
  set_target_properties(eou_python PROPERTIES OUTPUT_NAME eou
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
  target_link_libraries(eou_python PRIVATE eou_core eou_warnings)
  if(EOU_BUILD_TESTS)
    # Registered only when pytest and numpy import, so a machine without them still passes.
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
      RESULT_VARIABLE eou_pytest_missing OUTPUT_QUIET ERROR_QUIET)
    if(eou_pytest_missing)
      message(STATUS "eou: ${Python3_EXECUTABLE} cannot import pytest and numpy; Python tests not registered")
    else()
      add_test(NAME python.pytest
        COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider python/tests
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(python.pytest PROPERTIES TIMEOUT 300
        ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;EOU_BINARY=$<TARGET_FILE:eou_cli>;PYTHONDONTWRITEBYTECODE=1")
    endif()
  endif()
endif()

if(EOU_BUILD_FUZZ)
  set(EOU_FUZZ_SOURCES
    tests/fuzz/fuzz_batch_naming.cpp
    tests/fuzz/fuzz_compass_ipm.cpp
    tests/fuzz/fuzz_datasheet_yaml.cpp
    tests/fuzz/fuzz_ekf_scenario.cpp
    tests/fuzz/fuzz_formula.cpp
    tests/fuzz/fuzz_geomag_cof.cpp
    tests/fuzz/fuzz_inclinometer.cpp
    tests/fuzz/fuzz_ipm_yaml.cpp
    tests/fuzz/fuzz_iscwsa_json.cpp
    tests/fuzz/fuzz_model_convert.cpp
    tests/fuzz/fuzz_program_yaml.cpp
    tests/fuzz/fuzz_raw_survey_csv.cpp
    tests/fuzz/fuzz_sensor_log.cpp
    tests/fuzz/fuzz_survey_csv.cpp
    tests/fuzz/fuzz_tolerance.cpp
  )
  foreach(src ${EOU_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE eou_core)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    if(name STREQUAL "fuzz_batch_naming")
      target_link_libraries(${name} PRIVATE eou_cli_lib) # batch_driver.cpp lives in the CLI
    endif()
  endforeach()
endif()
