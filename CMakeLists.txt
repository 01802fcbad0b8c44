cmake_minimum_required(VERSION 3.25)
project(dodge VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DODGE_WERROR "Treat warnings on dodge's own targets as errors" ON)
option(DODGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DODGE_BUILD_BENCH "Build the Google Benchmark programs" ON)
# The policy's linear algebra is ~3x faster with a modern vector ISA than with baseline x86-64.
set(DODGE_MARCH "x86-64-v3" CACHE STRING "Value for -march= (x86-64-v3, native, or empty for none)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(DODGE_MARCH)
  add_compile_options(-march=${DODGE_MARCH})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DodgeTargets)

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)

add_subdirectory(lib)
add_subdirectory(idl)
add_subdirectory(train)
add_subdirectory(bench/suite)
add_subdirectory(cli)
add_subdirectory(agent)
add_subdirectory(monitor)

# `cmake --install build/release --prefix /usr/local` puts what a robot needs in place: the
# three programs, the Fast DDS profiles where dodge-agent looks for its default
# (<prefix>/share/dodge/dds/loopback.xml), the shipped policy and the systemd unit.
include(GNUInstallDirs)
install(TARGETS dodge dodge-agent dodge-monitor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES configs/dds/loopback.xml configs/dds/lan.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/dodge/dds)
install(FILES configs/policy/dodge.policy DESTINATION ${CMAKE_INSTALL_DATADIR}/dodge/policy)
install(FILES deploy/dodge-agent@.service DESTINATION lib/systemd/system)

if(DODGE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(DODGE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
