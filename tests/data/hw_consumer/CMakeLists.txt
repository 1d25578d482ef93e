# A controller project on the hardware side: asks the installed package for the hw
# component alone and links pneumarm::io_hw (the plant interface, the Modbus TCP plant,
# the one control loop). The package must then have found none of the simulation's,
# the fits' or the video's packages, and loaded none of the modules above io/hw.
cmake_minimum_required(VERSION 3.22)
project(pneumarm_hw_consumer LANGUAGES CXX)
find_package(pneumarm 0.1 REQUIRED COMPONENTS hw)
foreach(target mujoco::mujoco Ceres::ceres urdfdom::urdfdom_model tinyxml2::tinyxml2
               PkgConfig::OSMESA PkgConfig::LIBAV PkgConfig::FFTW PkgConfig::NLOPT PkgConfig::GSL
               pneumarm::pneumarm pneumarm::sim pneumarm::experiment pneumarm::emulator)
  if(TARGET ${target})
    message(FATAL_ERROR "find_package(pneumarm COMPONENTS hw) brought ${target}")
  endif()
endforeach()
add_executable(hw_consumer main.cpp)
target_link_libraries(hw_consumer PRIVATE pneumarm::io_hw)
