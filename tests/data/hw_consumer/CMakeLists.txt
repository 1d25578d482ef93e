# A controller project on the hardware side: links only pneumarm::io_hw (the plant
# interface, the Modbus TCP plant, the one control loop), no MuJoCo.
cmake_minimum_required(VERSION 3.22)
project(pneumarm_hw_consumer LANGUAGES CXX)
find_package(pneumarm 0.1 REQUIRED)
add_executable(hw_consumer main.cpp)
target_link_libraries(hw_consumer PRIVATE pneumarm::io_hw)
