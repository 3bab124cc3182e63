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
find_package(Threads REQUIRED)

# Core library: one folder per pipeline stage under src/hippo/.
file(GLOB HIPPO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/hippo/*/*.cpp)
add_library(hippo_core ${HIPPO_SOURCES})
target_include_directories(hippo_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(hippo_core PUBLIC Eigen3::Eigen Open3D::Open3D nlohmann_json::nlohmann_json
                                        PRIVATE PNG::PNG Threads::Threads)
target_compile_options(hippo_core PRIVATE -Wall -Wextra)

# CLI: a thin table of subcommands over the library.
file(GLOB HIPPO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/hippo/*.cpp)
add_executable(hippo ${HIPPO_APP_SOURCES})
target_link_libraries(hippo PRIVATE hippo_core CLI11::CLI11)
target_compile_options(hippo PRIVATE -Wall -Wextra)

enable_testing()
find_package(GTest REQUIRED)
file(GLOB_RECURSE HIPPO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
add_executable(hippo_tests ${HIPPO_TEST_SOURCES})
target_link_libraries(hippo_tests PRIVATE hippo_core GTest::gtest GTest::gtest_main)
target_compile_definitions(hippo_tests PRIVATE HIPPO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                               HIPPO_CLI_PATH="$<TARGET_FILE:hippo>")
add_dependencies(hippo_tests hippo)
include(GoogleTest)
gtest_discover_tests(hippo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
