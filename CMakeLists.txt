cmake_minimum_required(VERSION 3.20)
project(nmpc_sim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# build/compile_commands.json: the compile flags scripts/check_tidy.sh gives clang-tidy.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NMPC_SIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(NMPC_SIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(NMPC_SIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NMPC_SIM_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
option(NMPC_SIM_APP_IPOPT_CLOCK
       "nmpc-sim replaces Ipopt's getrusage clock by the monotonic clock (apps/nmpc-sim/ipopt_clock.cc)" ON)

if(NMPC_SIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.70 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_subdirectory(lib)
if(NMPC_SIM_SANITIZE)
  # Whoever uses the sanitized library, also once installed (the install
  # test's examples/closed_loop), must be built the same way: Eigen allocates
  # differently under __SANITIZE_ADDRESS__ (its handmade aligned malloc), so
  # mixing instrumented and plain code frees Eigen storage with the wrong
  # function; and the static library needs the sanitizer runtimes.
  target_compile_options(nmpc_sim INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(nmpc_sim INTERFACE -fsanitize=address,undefined)
endif()
add_subdirectory(apps/nmpc-sim)
if(NMPC_SIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NMPC_SIM_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_subdirectory(fuzz)
endif()

if(NMPC_SIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NMPC_SIM_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
