include(GoogleTest)
# controller plugins (control/plugin_abi.h): the example of docs/examples/plugin built in
# the tree (its own CMakeLists.txt builds it against the installed package), three
# libraries the loader must refuse and one whose law refuses its settings; the tests and the benchmark find them by these paths
add_library(pneumarm_example_plugin MODULE ${CMAKE_SOURCE_DIR}/docs/examples/plugin/pva_ff_plugin.cpp)
target_include_directories(pneumarm_example_plugin PRIVATE ${CMAKE_SOURCE_DIR}/include)
set_target_properties(pneumarm_example_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden)
set(pneumarm_plugin_definitions
    PNEUMARM_EXAMPLE_PLUGIN="$<TARGET_FILE:pneumarm_example_plugin>")
foreach(bad no_entry other_abi twice_declared refusing)
  add_library(pneumarm_test_plugin_${bad} MODULE ${CMAKE_SOURCE_DIR}/tests/data/plugins/${bad}.cpp)
  target_include_directories(pneumarm_test_plugin_${bad} PRIVATE ${CMAKE_SOURCE_DIR}/include)
  string(TOUPPER ${bad} bad_upper)
  list(APPEND pneumarm_plugin_definitions
       PNEUMARM_TEST_PLUGIN_${bad_upper}="$<TARGET_FILE:pneumarm_test_plugin_${bad}>")
endforeach()
pneumarm_add_tests(pneumatics pneumarm::pneumatics)
pneumarm_add_tests(inertia pneumarm::inertia pneumarm::sim)
# the cycle's tests run the shipped experiments' controllers (read through experiment/)
pneumarm_add_tests(control pneumarm::control pneumarm::experiment Eigen3::Eigen)
pneumarm_add_tests(config pneumarm::config)
pneumarm_add_tests(spec pneumarm::spec)
# the simulated plant is tested under the run that uses it (experiment/)
pneumarm_add_tests(sim pneumarm::sim pneumarm::experiment urdfdom::urdfdom_model)
pneumarm_add_tests(plot pneumarm::plot)
pneumarm_add_tests(experiment pneumarm::experiment)
# kept_jacobians_test wraps Ceres cost functions as the piston fit does (a private header)
pneumarm_add_tests(identify pneumarm::identify Ceres::ceres)
pneumarm_add_tests(render pneumarm::render)
# the hardware side's tests talk to the emulated unit (emulator/), as deploy does
pneumarm_add_tests(io/hw pneumarm::io_hw pneumarm::emulator)
pneumarm_add_tests(emulator pneumarm::emulator)
pneumarm_add_tests(sweep pneumarm::sweep)
# the CLI tests run the built program, and build its App (pneumarm_commands)
pneumarm_add_tests(cli pneumarm_commands)
if(TARGET test_cli)
  add_dependencies(test_cli pneumarm_cli)
endif()
# the Slurm tests submit jobs that run the built program
if(TARGET test_sweep)
  add_dependencies(test_sweep pneumarm_cli)
endif()

# the suites that load the plugins above
foreach(suite test_control test_spec test_cli)
  if(TARGET ${suite})
    target_compile_definitions(${suite} PRIVATE ${pneumarm_plugin_definitions})
    add_dependencies(${suite} pneumarm_example_plugin pneumarm_test_plugin_no_entry
                     pneumarm_test_plugin_other_abi pneumarm_test_plugin_twice_declared
                     pneumarm_test_plugin_refusing)
  endif()
endforeach()

# the installed package: a consumer project builds against it with find_package(pneumarm)
add_test(NAME install.consumer_builds_against_installed_package
         COMMAND ${CMAKE_SOURCE_DIR}/tests/data/consumer/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(install.consumer_builds_against_installed_package PROPERTIES TIMEOUT 600)

# a controller plugin built against the installed package, outside the tree, runs in
# `run`, `deploy --plant sim` and `deploy` against the emulator as the built-in law it copies
add_test(NAME install.plugin_consumer_runs_in_run_and_deploy
         COMMAND ${CMAKE_SOURCE_DIR}/tests/data/plugin_consumer/run.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(install.plugin_consumer_runs_in_run_and_deploy PROPERTIES TIMEOUT 600)

# the hardware side alone: a consumer of pneumarm::io_hw builds and links without MuJoCo
add_test(NAME install.hw_consumer_builds_without_mujoco
         COMMAND ${CMAKE_SOURCE_DIR}/tests/data/hw_consumer/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(install.hw_consumer_builds_without_mujoco PROPERTIES TIMEOUT 600)

# no include runs from a lower module to a higher one: every #include "pneumarm/..." of
# src/ and include/ against the modules' table declared in src/CMakeLists.txt; and the
# check itself finds exactly the offences planted in tests/data/layers_upward
add_test(NAME layers.no_include_runs_upward
         COMMAND ${CMAKE_COMMAND} -DTABLE=${PROJECT_BINARY_DIR}/pneumarmModules.cmake
                 -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/tests/layers/check_includes.cmake)
add_test(NAME layers.check_finds_planted_upward_includes
         COMMAND ${CMAKE_COMMAND} -DTABLE=${CMAKE_SOURCE_DIR}/tests/data/layers_upward/modules.cmake
                 -DROOT=${CMAKE_SOURCE_DIR}/tests/data/layers_upward
                 -DEXPECTED=${CMAKE_SOURCE_DIR}/tests/data/layers_upward/expected.txt
                 -P ${CMAKE_SOURCE_DIR}/tests/layers/check_includes.cmake)

# the documentation cannot go stale (tests/docs/docs_test.py, Debian's own interpreter):
# every link of the README and docs/ resolves and the README's first block is the set-up
# that .ci/run runs; every shell block of the README and docs/guides runs, shortened where
# a marker says so, in a copy of the data under test_tmp (docs/README.md has the markers)
add_test(NAME docs.links_and_setup
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/docs/docs_test.py links
                 --source ${CMAKE_SOURCE_DIR})
add_test(NAME docs.command_blocks_run
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/docs/docs_test.py blocks
                 --source ${CMAKE_SOURCE_DIR} --build ${CMAKE_BINARY_DIR}
                 --tmp ${CMAKE_BINARY_DIR}/test_tmp/docs)
set_tests_properties(docs.command_blocks_run PROPERTIES TIMEOUT 900)

# the reference rig (tests/reference_rig, Debian's interpreter, the standard library
# only): its own physics checked (chamber mass against the integrated flow, the
# isentrope, the excitation's speeds), then three of its 8 s logs identified by the CLI's
# piston model (docs/identify.md, "The reference rig")
add_test(NAME reference_rig.physics_and_identification
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/reference_rig/rig_test.py
                 --pneumarm $<TARGET_FILE:pneumarm_cli>
                 --tmp ${CMAKE_BINARY_DIR}/test_tmp/reference_rig)
set_tests_properties(reference_rig.physics_and_identification PROPERTIES TIMEOUT 600
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")

# the Python package: each tests/python/<stem>_test.py run by pytest under the
# interpreter the package is built for, on the build tree's package
if(PNEUMARM_BUILD_PYTHON)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/python/*_test.py)
  foreach(python_test ${python_tests})
    get_filename_component(stem ${python_test} NAME_WE)
    add_test(NAME python.${stem}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${python_test}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(python.${stem} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;PNEUMARM_SOURCE_DIR=${CMAKE_SOURCE_DIR};PNEUMARM_BINARY_DIR=${CMAKE_BINARY_DIR};TEST_TMPDIR=${CMAKE_BINARY_DIR}/test_tmp;MPLBACKEND=Agg;PNEUMARM_EXAMPLE_PLUGIN=$<TARGET_FILE:pneumarm_example_plugin>")
  endforeach()
  # the installed package: `cmake --install` puts it where the interpreter imports it
  add_test(NAME install.python_package_imports_from_the_installed_prefix
           COMMAND ${CMAKE_SOURCE_DIR}/tests/data/python_install/run.sh ${CMAKE_BINARY_DIR}
                   ${Python3_EXECUTABLE} ${PNEUMARM_PYTHON_INSTALL_DIR})
  set_tests_properties(install.python_package_imports_from_the_installed_prefix PROPERTIES
                       TIMEOUT 600)
endif()
