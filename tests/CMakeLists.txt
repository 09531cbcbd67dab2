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
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})  # ctest -L ff_io_tests
endfunction()

ff_add_test_suite(ff_core_tests core ff::analytic ff::io)
ff_add_test_suite(ff_analytic_tests analytic ff::analytic ff::io)
ff_add_test_suite(ff_io_tests io ff::io ff::view3d PNG::PNG)
ff_add_test_suite(ff_solve_tests solve ff::solve ff::analytic)
ff_add_test_suite(ff_render_tests render ff::render ff::analytic)
ff_add_test_suite(ff_raster_tests raster ff::raster ff::analytic ff::io)
if(FF_WITH_GL)
  ff_add_test_suite(ff_gl_tests raster_gl ff::raster_gl ff::analytic ff::io)
endif()
if(FF_WITH_EMBREE)
  ff_add_test_suite(ff_rays_tests rays ff::rays ff::io)
  if(FF_WITH_GL)
    target_link_libraries(ff_rays_tests PRIVATE ff::raster_gl)
  endif()
endif()
ff_add_test_suite(ff_auto_tests auto ff::auto ff::io)
ff_add_test_suite(ff_methods_tests methods ff::methods ff::io)
ff_add_test_suite(ff_study_tests study ff::study)
ff_add_test_suite(ff_cli_tests cli ff::io ff::analytic PNG::PNG)
if(FF_WITH_HDF5)
  target_link_libraries(ff_cli_tests PRIVATE ff::h5)
endif()
find_program(FF_MPIRUN mpirun)
if(FF_WITH_MPI AND FF_MPIRUN)
  target_compile_definitions(ff_cli_tests PRIVATE FF_TEST_MPI=1)
endif()
if(TARGET ff_cli_tests)
  add_dependencies(ff_cli_tests formfactor)
endif()
if(FF_WITH_EXR)
  if(FF_WITH_GL)
    ff_add_test_suite(ff_exr_tests exr ff::exr ff::raster_gl ff::io ff::analytic)
  else()
    ff_add_test_suite(ff_exr_tests exr ff::exr ff::io ff::analytic)
  endif()
  target_compile_definitions(ff_exr_tests PRIVATE FF_BUILD_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(ff_exr_tests formfactor)
endif()

# The Python module (src/python) by pytest, against the CLI's outputs: build/python on PYTHONPATH, the
# interpreter the module was built for. -rs prints why a test was skipped (no GL context).
if(FF_WITH_PYTHON)
  add_test(NAME ff_python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest tests/python -q -rs -p no:cacheprovider
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(ff_python_tests PROPERTIES LABELS ff_python_tests
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;FF_SOURCE_DIR=${PROJECT_SOURCE_DIR};FF_FORMFACTOR_EXE=$<TARGET_FILE:formfactor>")
endif()
