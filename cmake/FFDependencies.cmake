# Every dependency comes from Debian 12's packages (scripts/setup.sh installs them).
find_package(glm REQUIRED)          # libglm-dev
find_package(CLI11 REQUIRED)        # libcli11-dev
find_package(nlohmann_json 3 REQUIRED)  # nlohmann-json3-dev
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # libeigen3-dev (the radiosity solve, src/solve)
find_package(PNG REQUIRED)          # libpng-dev (the images of `render`, io/png_writer.h)

# libpng, zlib and libquadmath as the layers link them: shared, or their archives for a target that
# sets the property FF_STATIC_DEPS (the light executable: fewer objects to map and relocate at its
# start), where the archives exist (libpng-dev, zlib1g-dev and GCC ship them).
find_library(FF_PNG_ARCHIVE NAMES libpng16.a libpng.a)
find_library(FF_Z_ARCHIVE NAMES libz.a)
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libquadmath.a OUTPUT_VARIABLE FF_QUADMATH_ARCHIVE
                OUTPUT_STRIP_TRAILING_WHITESPACE)
set(FF_STATIC "$<BOOL:$<TARGET_PROPERTY:FF_STATIC_DEPS>>")
add_library(ff_png INTERFACE)
target_include_directories(ff_png INTERFACE ${PNG_INCLUDE_DIRS})
target_compile_definitions(ff_png INTERFACE ${PNG_DEFINITIONS})
if(FF_PNG_ARCHIVE AND FF_Z_ARCHIVE)
  target_link_libraries(ff_png INTERFACE "$<${FF_STATIC}:${FF_PNG_ARCHIVE}>" "$<${FF_STATIC}:${FF_Z_ARCHIVE}>"
                                         "$<${FF_STATIC}:m>" "$<$<NOT:${FF_STATIC}>:PNG::PNG>")
else()
  target_link_libraries(ff_png INTERFACE PNG::PNG)
endif()
add_library(ff_quadmath INTERFACE)
if(IS_ABSOLUTE "${FF_QUADMATH_ARCHIVE}" AND EXISTS "${FF_QUADMATH_ARCHIVE}")
  target_link_libraries(ff_quadmath INTERFACE "$<${FF_STATIC}:${FF_QUADMATH_ARCHIVE}>" "$<$<NOT:${FF_STATIC}>:quadmath>")
else()
  target_link_libraries(ff_quadmath INTERFACE quadmath)
endif()
if(FF_BUILD_TESTS)
  find_package(GTest REQUIRED)      # googletest / libgtest-dev
endif()
if(FF_BUILD_BENCH)
  find_package(benchmark QUIET)     # libbenchmark-dev (optional: bench drivers work without it)
endif()
