# Modules, listed so that each one names only what it may include (DESIGN.md).
pneumarm_add_module(pneumatics)
pneumarm_add_module(inertia)
pneumarm_add_module(control)
pneumarm_add_module(config DEPS yaml-cpp)
target_compile_definitions(pneumarm_config PRIVATE
  PNEUMARM_SOURCE_DATA_DIR="${PNEUMARM_SOURCE_DATA_DIR}"
  PNEUMARM_INSTALL_DATA_DIR="${PNEUMARM_INSTALL_DATA_DIR}")
pneumarm_add_module(sim DEPS pneumarm::pneumatics pneumarm::inertia pneumarm::control
                    pneumarm::config mujoco::mujoco Eigen3::Eigen
                    PRIVATE_DEPS urdfdom::urdfdom_model)
pneumarm_add_module(experiment DEPS pneumarm::sim nlohmann_json::nlohmann_json Threads::Threads)
pneumarm_add_module(render DEPS pneumarm::sim pneumarm::experiment Threads::Threads
                    PRIVATE_DEPS PkgConfig::OSMESA PkgConfig::LIBAV)
pneumarm_add_module(identify DEPS pneumarm::experiment Threads::Threads
                    PRIVATE_DEPS PkgConfig::NLOPT)
pneumarm_add_module(io DEPS pneumarm::sim pneumarm::experiment Threads::Threads
                   PRIVATE_DEPS PkgConfig::LIBMODBUS)

# pneumarm::pneumarm: the whole toolkit, for consumers of the installed package.
add_library(pneumarm INTERFACE)
add_library(pneumarm::pneumarm ALIAS pneumarm)
target_link_libraries(pneumarm INTERFACE pneumarm_pneumatics pneumarm_inertia pneumarm_control
  pneumarm_config pneumarm_sim pneumarm_experiment pneumarm_identify pneumarm_render pneumarm_io)
install(TARGETS pneumarm EXPORT pneumarmTargets)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(pneumarm_cli ${cli_sources})
set_target_properties(pneumarm_cli PROPERTIES OUTPUT_NAME pneumarm)
target_compile_options(pneumarm_cli PRIVATE ${PNEUMARM_WARNINGS})
target_link_libraries(pneumarm_cli PRIVATE pneumarm CLI11::CLI11)
install(TARGETS pneumarm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
