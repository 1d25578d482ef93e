# A project of a pneumarm user: finds the installed package and links the toolkit.
cmake_minimum_required(VERSION 3.22)
project(pneumarm_consumer LANGUAGES CXX)
find_package(pneumarm 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pneumarm::pneumarm)
