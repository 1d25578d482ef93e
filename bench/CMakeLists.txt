file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# the Python package's benchmark embeds the interpreter: a program of its own
list(REMOVE_ITEM bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/python_bench.cpp)
if(bench_sources)
  add_executable(pneumarm_bench ${bench_sources})
  target_compile_options(pneumarm_bench PRIVATE ${PNEUMARM_WARNINGS})
  target_link_libraries(pneumarm_bench PRIVATE pneumarm benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(pneumarm_bench PRIVATE PNEUMARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                    PNEUMARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # the plugin row's benchmark loads the example plugin (tests/CMakeLists.txt builds it)
  if(TARGET pneumarm_example_plugin)
    target_compile_definitions(pneumarm_bench PRIVATE
      PNEUMARM_EXAMPLE_PLUGIN="$<TARGET_FILE:pneumarm_example_plugin>")
    add_dependencies(pneumarm_bench pneumarm_example_plugin)
  endif()
  # the Slurm benchmark runs the built program, locally and as array tasks
  if(TARGET pneumarm_cli)
    add_dependencies(pneumarm_bench pneumarm_cli)
  endif()
endif()

# pneumarm.run with Python controllers against the C++ one (python_bench.cpp): the
# interpreter embedded, the package imported from the build tree
if(PNEUMARM_BUILD_PYTHON)
  add_executable(pneumarm_python_bench python_bench.cpp)
  target_compile_options(pneumarm_python_bench PRIVATE ${PNEUMARM_WARNINGS})
  target_link_libraries(pneumarm_python_bench PRIVATE pybind11::embed benchmark::benchmark)
  target_compile_definitions(pneumarm_python_bench PRIVATE
    PNEUMARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PNEUMARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(pneumarm_python_bench pneumarm_python)
endif()
