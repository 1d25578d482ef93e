# Every dependency is a Debian 12 package; scripts/setup installs them.
# Debian's mujoco config names /usr/include/libqhull_r (package libqhull-dev) as an include dir
find_package(mujoco 2.2.2 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(urdfdom REQUIRED CONFIG)
find_package(tinyxml2 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(Ceres REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
pkg_check_modules(LIBMODBUS REQUIRED IMPORTED_TARGET libmodbus)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
# libcsv (Debian's libcsv-dev) ships no pkg-config file or CMake package
find_path(PNEUMARM_LIBCSV_INCLUDE_DIR csv.h REQUIRED)
find_library(PNEUMARM_LIBCSV_LIBRARY csv REQUIRED)
if(PNEUMARM_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
endif()
if(PNEUMARM_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
endif()
if(PNEUMARM_BUILD_PYTHON)
  # the Python package is built for Debian's own interpreter, whose packages it needs
  # (python3-pybind11, python3-numpy, python3-pytest): not the first python3 on PATH,
  # which may be another installation without them. Recorded in the cache.
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "The Python interpreter the pneumarm package is built for and tested with")
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                  RESULT_VARIABLE pneumarm_numpy_missing OUTPUT_QUIET ERROR_QUIET)
  if(pneumarm_numpy_missing)
    message(FATAL_ERROR "${Python3_EXECUTABLE} cannot import numpy: run scripts/setup "
                        "(python3-numpy), or configure with -DPNEUMARM_BUILD_PYTHON=OFF")
  endif()
  find_package(pybind11 2.6 REQUIRED CONFIG)
endif()
