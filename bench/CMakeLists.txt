file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(bench_sources)
  add_executable(pneumarm_bench ${bench_sources})
  target_compile_options(pneumarm_bench PRIVATE ${PNEUMARM_WARNINGS})
  target_link_libraries(pneumarm_bench PRIVATE pneumarm benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(pneumarm_bench PRIVATE PNEUMARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                    PNEUMARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # the Slurm benchmark runs the built program, locally and as array tasks
  if(TARGET pneumarm_cli)
    add_dependencies(pneumarm_bench pneumarm_cli)
  endif()
endif()
