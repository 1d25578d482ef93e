# A controller plugin built outside pneumarm's tree against its installed package:
#   cmake -S docs/examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=<pneumarm's prefix>
#   cmake --build build-plugin
# gives build-plugin/libpva_ff_plugin.so, for an experiment's
#   controller: {type: plugin, library: <path to it>, params: {gain_scale: 1}}
cmake_minimum_required(VERSION 3.22)
project(pva_ff_plugin LANGUAGES CXX)
# the control component alone: the plugin needs its headers (control/plugin_abi.h,
# control/controller_plugin.hpp) and links none of pneumarm's code
find_package(pneumarm 0.1 REQUIRED COMPONENTS control)
add_library(pva_ff_plugin MODULE pva_ff_plugin.cpp)
target_link_libraries(pva_ff_plugin PRIVATE pneumarm::control)
set_target_properties(pva_ff_plugin PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
