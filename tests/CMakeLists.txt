include(GoogleTest)
# One test binary per layer, each discovered by CTest.
function(ff_add_test_suite name dir)  # extra arguments: more libraries to link
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ff::core ${ARGN} GTest::gtest GTest::gtest_main ff_warnings)
  target_compile_definitions(${name} PRIVATE
    FF_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FF_FORMFACTOR_EXE="$<TARGET_FILE:formfactor>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

ff_add_test_suite(ff_core_tests core)
ff_add_test_suite(ff_analytic_tests analytic)
ff_add_test_suite(ff_io_tests io)
ff_add_test_suite(ff_raster_tests raster ff::itembuffer)
if(FF_WITH_GL)
  ff_add_test_suite(ff_gl_tests raster_gl ff::raster)
endif()
if(FF_WITH_EMBREE)
  ff_add_test_suite(ff_mc_tests mc ff::rays)
endif()
ff_add_test_suite(ff_cli_tests cli)
if(TARGET ff_cli_tests)
  add_dependencies(ff_cli_tests formfactor)
endif()
