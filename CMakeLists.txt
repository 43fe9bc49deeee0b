cmake_minimum_required(VERSION 3.25)

# The version is defined here and nowhere else; headers, the CLI, the model
# provenance and the installed CMake/pkg-config packages all read it from here.
project(hndp VERSION 0.1.0 LANGUAGES C CXX)

option(HNDP_RUNTIME_ONLY "Build only runtime/ and firmware_bridge/ (no Ceres, no OpenCV)" OFF)
option(HNDP_WERROR "Treat compiler warnings as errors" ON)
option(HNDP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(HNDP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HNDP_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HNDP_FUZZ "Build libFuzzer targets (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HndpOptions)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(FlatBuffers REQUIRED CONFIG)
find_package(Threads REQUIRED)
if(NOT HNDP_RUNTIME_ONLY)
  find_package(Ceres REQUIRED)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn highgui)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
endif()

add_subdirectory(schemas)
add_subdirectory(runtime)
add_subdirectory(firmware_bridge)
if(NOT HNDP_RUNTIME_ONLY)
  add_subdirectory(trainer)
endif()
add_subdirectory(tools)

if(HNDP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
