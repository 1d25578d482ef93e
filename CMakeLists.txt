cmake_minimum_required(VERSION 3.22)
project(pneumarm VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Simulation, reproduction and deployment of a parameterized PVA controller for a 5-DOF pneumatic cylindrical robot")

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not supported: use cmake -S . -B build")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PNEUMARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PNEUMARM_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(PNEUMARM_BUILD_PYTHON "Build the pneumarm Python package (pybind11, numpy)" ON)

include(GNUInstallDirs)
include(cmake/PneumarmDependencies.cmake)
include(cmake/PneumarmModule.cmake)

# Where the installed (or source) tree keeps the model and configuration: compiled
# into the library so that the programs find their embedded defaults.
set(PNEUMARM_SOURCE_DATA_DIR ${CMAKE_SOURCE_DIR})
set(PNEUMARM_INSTALL_DATA_DIR ${CMAKE_INSTALL_FULL_DATADIR}/pneumarm)

add_subdirectory(src)
if(PNEUMARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PNEUMARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- install and package config ----
install(DIRECTORY include/pneumarm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY mjcf config DESTINATION ${CMAKE_INSTALL_DATADIR}/pneumarm)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/pneumarmConfig.cmake.in
  ${CMAKE_BINARY_DIR}/pneumarmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pneumarm)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/pneumarmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/pneumarmConfig.cmake ${CMAKE_BINARY_DIR}/pneumarmConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pneumarm)
