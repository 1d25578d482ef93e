# pneumarm_add_module(DIR DEPS ...): a static library pneumarm_<NAME> from
# src/<DIR>/*.cpp with the public headers of include/pneumarm/<DIR>/; NAME is DIR with
# "/" as "_" (io/hw -> pneumarm_io_hw, pneumarm::io_hw).
set(PNEUMARM_WARNINGS -Wall -Wextra -Wpedantic)
function(pneumarm_add_module dir)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  string(REPLACE "/" "_" name ${dir})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${dir}/*.cpp)
  if(sources)
    add_library(pneumarm_${name} STATIC ${sources})
    set(scope PUBLIC)
    target_compile_options(pneumarm_${name} PRIVATE ${PNEUMARM_WARNINGS})
    target_link_libraries(pneumarm_${name} PRIVATE ${ARG_PRIVATE_DEPS})
  else()
    # a module still without sources is header-only until its first .cpp lands
    add_library(pneumarm_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(pneumarm::${name} ALIAS pneumarm_${name})
  target_include_directories(pneumarm_${name} ${scope}
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(pneumarm_${name} ${scope} cxx_std_17)
  target_link_libraries(pneumarm_${name} ${scope} ${ARG_DEPS})
  set_target_properties(pneumarm_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS pneumarm_${name} EXPORT pneumarmTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# pneumarm_add_tests(DIR LIBS ...): one GoogleTest program test_<NAME> from
# tests/<DIR>/*_test.cpp (NAME as in pneumarm_add_module), registered with ctest
# through gtest_discover_tests.
function(pneumarm_add_tests dir)
  string(REPLACE "/" "_" name ${dir})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${dir}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_compile_options(test_${name} PRIVATE ${PNEUMARM_WARNINGS})
  target_link_libraries(test_${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${name} PRIVATE
    PNEUMARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PNEUMARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # the tests' temporary folders (::testing::TempDir()) in this build tree, so that the
  # suites of two build trees on one machine never remove each other's
  set(test_tmp ${CMAKE_BINARY_DIR}/test_tmp)
  file(MAKE_DIRECTORY ${test_tmp})
  # suites named *RealTime* measure the scheduling they get: they run alone
  gtest_discover_tests(test_${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                       TEST_FILTER "-*RealTime*.*"
                       DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT TEST_TMPDIR=${test_tmp})
  gtest_discover_tests(test_${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                       TEST_FILTER "*RealTime*.*"
                       DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT TEST_TMPDIR=${test_tmp})
endfunction()
