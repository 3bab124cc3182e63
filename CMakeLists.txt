cmake_minimum_required(VERSION 3.22)
project(hippo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Open3D REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)  # the register hypotheses and the tracker's crop loops

# Core library: one folder per pipeline stage under src/hippo/ (layers: README "Code map").
file(GLOB HIPPO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/hippo/*/*.cpp)
list(FILTER HIPPO_SOURCES EXCLUDE REGEX "/src/hippo/testing/")
add_library(hippo_core ${HIPPO_SOURCES})
target_include_directories(hippo_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
# PIC: the Python module links the same library.
set_target_properties(hippo_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(hippo_core PUBLIC Eigen3::Eigen Open3D::Open3D nlohmann_json::nlohmann_json
                                        PRIVATE PNG::PNG JPEG::JPEG Threads::Threads OpenMP::OpenMP_CXX)
target_compile_options(hippo_core PRIVATE -Wall -Wextra)

# Fixtures and baselines (the stand-in prior, the Open3D registration and ICP
# baselines): linked by the tests and the CLI's bench and stand-in commands,
# never by hippo_core or the Python module.
file(GLOB HIPPO_TESTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/hippo/testing/*.cpp)
add_library(hippo_testing STATIC ${HIPPO_TESTING_SOURCES})
target_link_libraries(hippo_testing PUBLIC hippo_core)
target_compile_options(hippo_testing PRIVATE -Wall -Wextra)

# CLI: a thin table of subcommands over the library.
file(GLOB HIPPO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/hippo/*.cpp)
add_executable(hippo ${HIPPO_APP_SOURCES})
target_link_libraries(hippo PRIVATE hippo_core hippo_testing CLI11::CLI11)
target_compile_options(hippo PRIVATE -Wall -Wextra)

enable_testing()
find_package(GTest REQUIRED)
file(GLOB_RECURSE HIPPO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
# fuzz/targets.cpp: the seed corpora and fuzz regressions are replayed as tests.
add_executable(hippo_tests ${HIPPO_TEST_SOURCES} ${CMAKE_SOURCE_DIR}/fuzz/targets.cpp)
target_link_libraries(hippo_tests PRIVATE hippo_core hippo_testing GTest::gtest GTest::gtest_main)
target_compile_definitions(hippo_tests PRIVATE HIPPO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                               HIPPO_CLI_PATH="$<TARGET_FILE:hippo>")
add_dependencies(hippo_tests hippo)
include(GoogleTest)
gtest_discover_tests(hippo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
# The layering of src/hippo/ (README "Code map"): a stage includes only its own
# headers and lower layers.
add_test(NAME layering COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check_layers.sh ${CMAKE_SOURCE_DIR}/src/hippo)

# libFuzzer targets (bench/fuzz.sh configures a clang build with -DHIPPO_FUZZ=ON
# and -fsanitize=fuzzer-no-link,address,undefined for everything).
option(HIPPO_FUZZ "build the libFuzzer targets of fuzz/ (clang only)" OFF)
if(HIPPO_FUZZ)
  foreach(pair Ply:ply Obj:obj BopJson:bop_json ResultsCsv:results_csv ImageFile:image PriorOutput:prior_output)
    string(REPLACE ":" ";" parts ${pair})
    list(GET parts 0 target)
    list(GET parts 1 lower)
    add_executable(fuzz_${lower} ${CMAKE_SOURCE_DIR}/fuzz/entry.cpp ${CMAKE_SOURCE_DIR}/fuzz/targets.cpp)
    target_compile_definitions(fuzz_${lower} PRIVATE HIPPO_FUZZ_TARGET=${target})
    target_link_libraries(fuzz_${lower} PRIVATE hippo_core)
    target_link_options(fuzz_${lower} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# Python module `hippo` (Debian's pybind11, for /usr/bin/python3), in build/python/.
set(PYTHON_EXECUTABLE /usr/bin/python3)
set(Python_EXECUTABLE /usr/bin/python3)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND)
  # NO_EXTRAS: no LTO (a serial LTO link of the whole library costs minutes on 2 cores).
  file(GLOB HIPPO_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/*.cpp)
  pybind11_add_module(hippo_python NO_EXTRAS ${HIPPO_PYTHON_SOURCES})
  set_target_properties(hippo_python PROPERTIES OUTPUT_NAME hippo LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(hippo_python PRIVATE hippo_core)
  add_test(NAME python_tests COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python_tests PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;HIPPO_CLI=$<TARGET_FILE:hippo>;HIPPO_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
else()
  message(WARNING "pybind11 not found: the Python module is not built (scripts/setup.sh installs pybind11-dev)")
endif()
