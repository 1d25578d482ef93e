# Modules, listed so that each one names only what it may include (DESIGN.md).
pneumarm_add_module(config DEPS yaml-cpp PRIVATE_DEPS ${PNEUMARM_LIBCSV_LIBRARY})
target_include_directories(pneumarm_config PRIVATE ${PNEUMARM_LIBCSV_INCLUDE_DIR})
pneumarm_add_module(pneumatics)
pneumarm_add_module(inertia DEPS pneumarm::config)
pneumarm_add_module(control DEPS pneumarm::inertia)
# the schema: experiments and robot profiles as plain structs, every key declared once
pneumarm_add_module(spec DEPS pneumarm::pneumatics pneumarm::control pneumarm::config)
target_compile_definitions(pneumarm_config PRIVATE
  PNEUMARM_SOURCE_DATA_DIR="${PNEUMARM_SOURCE_DATA_DIR}"
  PNEUMARM_INSTALL_DATA_DIR="${PNEUMARM_INSTALL_DATA_DIR}"
  PNEUMARM_VERSION="${PROJECT_VERSION}")
# the hardware side of the wire: plant interface, Modbus TCP plant, the one control
# loop, safety, deployment, the run log. No MuJoCo (tests/data/hw_consumer checks it).
pneumarm_add_module(io/hw DEPS pneumarm::control pneumarm::inertia pneumarm::config
                    nlohmann_json::nlohmann_json Threads::Threads
                    PRIVATE_DEPS PkgConfig::LIBMODBUS)
pneumarm_add_module(sim DEPS pneumarm::pneumatics pneumarm::inertia pneumarm::control pneumarm::spec
                    pneumarm::config pneumarm::io_hw mujoco::mujoco Eigen3::Eigen
                    PRIVATE_DEPS urdfdom::urdfdom_model tinyxml2::tinyxml2)
pneumarm_add_module(experiment DEPS pneumarm::sim pneumarm::io_hw nlohmann_json::nlohmann_json
                    Threads::Threads PRIVATE_DEPS PkgConfig::FFTW)
pneumarm_add_module(render DEPS pneumarm::sim pneumarm::experiment Threads::Threads
                    PRIVATE_DEPS PkgConfig::OSMESA PkgConfig::LIBAV)
# the device side of the wire: the simulation served as the I/O unit over Modbus TCP
pneumarm_add_module(io/emulator DEPS pneumarm::io_hw pneumarm::sim pneumarm::experiment
                    Threads::Threads PRIVATE_DEPS PkgConfig::LIBMODBUS)
pneumarm_add_module(identify DEPS pneumarm::experiment pneumarm::sim Threads::Threads
                    PRIVATE_DEPS Ceres::ceres PkgConfig::NLOPT)
pneumarm_add_module(sweep DEPS pneumarm::experiment pneumarm::sim Threads::Threads
                    PRIVATE_DEPS PkgConfig::GSL)

# pneumarm::pneumarm: the whole toolkit, for consumers of the installed package.
add_library(pneumarm INTERFACE)
add_library(pneumarm::pneumarm ALIAS pneumarm)
target_link_libraries(pneumarm INTERFACE pneumarm_pneumatics pneumarm_inertia pneumarm_control
  pneumarm_spec pneumarm_config pneumarm_io_hw pneumarm_sim pneumarm_experiment pneumarm_render
  pneumarm_io_emulator pneumarm_identify pneumarm_sweep)
install(TARGETS pneumarm EXPORT pneumarmTargets)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(pneumarm_cli ${cli_sources})
set_target_properties(pneumarm_cli PROPERTIES OUTPUT_NAME pneumarm)
target_compile_options(pneumarm_cli PRIVATE ${PNEUMARM_WARNINGS})
target_link_libraries(pneumarm_cli PRIVATE pneumarm CLI11::CLI11)
install(TARGETS pneumarm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# the Python package (src/python/: the bindings and the pure-Python part)
if(PNEUMARM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
