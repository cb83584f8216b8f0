cmake_minimum_required(VERSION 3.20)
project(sonar VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SONAR_BUILD_TESTS "Build the GoogleTest suite" ON)
# Hardening builds (docs/hardening.md): `make check-sanitize` and `make fuzz`.
set(SONAR_SANITIZE "" CACHE STRING
    "Sanitizers for every target, e.g. address,undefined or thread (empty: none)")
option(SONAR_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (Clang only)" OFF)
set(SONAR_SANITIZE_SKIP "" CACHE STRING
    "Checks left out of SONAR_SANITIZE, e.g. alignment,null (docs/hardening.md says which and why)")
if(SONAR_SANITIZE)
  add_compile_options(-fsanitize=${SONAR_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SONAR_SANITIZE})
  if(SONAR_SANITIZE_SKIP)
    add_compile_options(-fno-sanitize=${SONAR_SANITIZE_SKIP})
  endif()
endif()
if(SONAR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SONAR_BUILD_FUZZERS needs Clang (CXX=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # libFuzzer's coverage only in the files that read outside input (fuzz/coverage.allowlist):
  # the renderer, maps and planners stay uninstrumented, so the unit suite in the same build
  # folder runs at sanitizer speed. Only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link
                      -fsanitize-coverage-allowlist=${PROJECT_SOURCE_DIR}/fuzz/coverage.allowlist)
endif()

# The Python package (python/, docs/python.md). Its extension links the project's static
# libraries, so they are built position-independent; not in the sanitizer and fuzzing folders.
if(SONAR_SANITIZE OR SONAR_BUILD_FUZZERS)
  set(SONAR_PYTHON_DEFAULT OFF)
else()
  set(SONAR_PYTHON_DEFAULT ON)
endif()
option(SONAR_BUILD_PYTHON "Build the sonar Python package into build/python/sonar" ${SONAR_PYTHON_DEFAULT})
if(SONAR_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # No interposition of our own functions: -fPIC would otherwise keep GCC from inlining them.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
set(SONAR_OPENCV_MODULES core imgproc imgcodecs videoio)
include(${PROJECT_SOURCE_DIR}/cmake/SonarOpenCV.cmake)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
# cpp-httplib from Debian's libcpp-httplib-dev: a compiled library found through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

# Warnings are attached per target through this interface library, never globally.
add_library(sonar_warnings INTERFACE)
target_compile_options(sonar_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

add_subdirectory(src/sonar/core)
add_subdirectory(src/sonar/sim)
add_subdirectory(src/sonar/perception)
add_subdirectory(src/sonar/mapping)
add_subdirectory(src/sonar/prediction)
add_subdirectory(src/sonar/viz)
add_subdirectory(src/sonar/planning)
add_subdirectory(src/sonar/policy)
add_subdirectory(src/sonar/eval)
add_subdirectory(src/apps/sonar)

if(SONAR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(SONAR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(SONAR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
