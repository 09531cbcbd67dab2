# One static library per layer, each linking only the layers below it (README "Architecture"):
#   cli · python                          formfactor: options -> method -> sinks -> writers; the
#                                         Python module (import formfactor): the same, into NumPy
#   study                                 the accuracy study
#   methods                               every method by name (MethodSpec -> MatrixMethod)
#   auto · view3d                         auto's plan and error model; View3D's pipeline on a .vs3 model
#   io · exr                              scene readers and matrix writers; item-buffer dumps (OpenEXR)
#   analytic · raster · raster_gl · rays  the methods' kernels: pair integrals; item buffers without GL
#                                         and their GL renderer; Embree ray casting (on analytic)
#   render                                light per colour channel, a CPU rasterizer, PNG-ready images (on solve)
#   solve                                 the gray diffuse radiosity system (Eigen), on core alone
#   core                                  geometry, scene, receivers, quadrature, matrices, sinks
# cmake/FFCheckLayers.cmake fails the build when a file includes a header across a forbidden seam.
file(GLOB_RECURSE FF_ALL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(FF_LAYER_STAMP ${CMAKE_CURRENT_BINARY_DIR}/layer_check.stamp)
add_custom_command(OUTPUT ${FF_LAYER_STAMP}
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DSTAMP=${FF_LAYER_STAMP}
          -P ${PROJECT_SOURCE_DIR}/cmake/FFCheckLayers.cmake
  DEPENDS ${FF_ALL_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/FFCheckLayers.cmake
  COMMENT "Checking the layer rule of src/")
add_custom_target(ff_layer_check DEPENDS ${FF_LAYER_STAMP})

# ff_add_layer(<name> <folder> [libraries...]): ff_<name> (alias ff::<name>) from src/<folder>/*.cpp.
function(ff_add_layer name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  add_library(ff_${name} STATIC ${sources})
  add_library(ff::${name} ALIAS ff_${name})
  target_link_libraries(ff_${name} PUBLIC ${ARGN} PRIVATE ff_warnings)
  add_dependencies(ff_${name} ff_layer_check)
endfunction()

# core: no GL, no Embree, no files, no other layer.
ff_add_layer(core core glm::glm nlohmann_json::nlohmann_json Threads::Threads)
# The city is the same scene bit for bit on every machine: no fused multiply-adds in its coordinates
# (GCC contracts a*b+c by default where the target has FMA, as aarch64 does).
set_source_files_properties(core/city_scenes.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(ff_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(ff_core PUBLIC FF_VERSION="${PROJECT_VERSION}")

# analytic: point-to-polygon and polygon-to-polygon integrals, the pair methods, adaptive, the
# closed-form catalogue (quadmath).
ff_add_layer(analytic analytic ff::core ff_quadmath)
# quadmath.h lives in GCC's own include folder, which clang (the fuzz build) does not search; after
# every other folder, so clang's own intrinsics headers still win.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  execute_process(COMMAND gcc -print-file-name=include OUTPUT_VARIABLE FF_GCC_INCLUDE
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT EXISTS ${FF_GCC_INCLUDE}/quadmath.h)
    message(FATAL_ERROR "quadmath.h not found in GCC's include folder '${FF_GCC_INCLUDE}' (gcc, libgcc-12-dev)")
  endif()
  target_compile_options(ff_analytic PUBLIC -idirafter ${FF_GCC_INCLUDE})
endif()

# solve: the radiosity system over a matrix (boundary conditions, dense LU or BiCGSTAB). No GL, no
# method: it reads a matrix whoever computed it.
ff_add_layer(solve solve ff::core)
target_link_libraries(ff_solve PRIVATE Eigen3::Eigen)

# raster: item-buffer layouts, delta form-factor tables, reduction and the CPU reference rasterizer.
# No GL: the GL renderer fills its buffers, everything else reads them.
ff_add_layer(raster raster ff::core)

# io: scene readers (OBJ, STL, .vs3, builtin), matrix writers and the PNG writer (libpng-dev). Calls no
# method.
ff_add_layer(io io ff::core)
target_link_libraries(ff_io PRIVATE ff_png)

# render: materials, the render mesh, the light solve per colour channel, a CPU rasterizer, shading and
# tone mapping. No GL and no method: it draws a solution whoever computed the factors.
ff_add_layer(render render ff::solve)

# h5: streamed matrices as HDF5 (compressed sparse rows). The only target that includes HDF5; built
# when Debian's libhdf5-dev is present (scripts/setup.sh installs it).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(FF_HDF5 QUIET IMPORTED_TARGET hdf5)
endif()
if(FF_HDF5_FOUND)
  set(FF_WITH_HDF5 ON CACHE BOOL "Build the HDF5 matrix output")
else()
  set(FF_WITH_HDF5 OFF CACHE BOOL "Build the HDF5 matrix output")
  message(WARNING "HDF5 not found: building without the .h5 output (libhdf5-dev)")
endif()
if(FF_WITH_HDF5)
  ff_add_layer(h5 h5 ff::io)
  target_link_libraries(ff_h5 PRIVATE PkgConfig::FF_HDF5)
  target_compile_definitions(ff_h5 PUBLIC FF_WITH_HDF5=1)
endif()

# mpi: rows over MPI ranks (Open MPI from Debian: libopenmpi-dev). The only target that includes MPI.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  set(FF_WITH_MPI ON CACHE BOOL "Build the MPI row distribution")
else()
  set(FF_WITH_MPI OFF CACHE BOOL "Build the MPI row distribution")
  message(WARNING "MPI not found: building without mpirun support (libopenmpi-dev)")
endif()
if(FF_WITH_MPI)
  ff_add_layer(mpi mpi ff::core)
  target_link_libraries(ff_mpi PUBLIC MPI::MPI_CXX)
  target_compile_definitions(ff_mpi PUBLIC FF_WITH_MPI=1)
endif()

# raster_gl: headless GL (EGL, OSMesa, both opened at run time) and the item-buffer renderer. The only
# target that includes GL headers; built when the headers are present (scripts/setup.sh installs them).
include(EmbedShaders)
find_path(FF_GLCOREARB_INCLUDE GL/glcorearb.h)
find_path(FF_EGL_INCLUDE EGL/egl.h)
find_path(FF_OSMESA_INCLUDE GL/osmesa.h)
if(FF_GLCOREARB_INCLUDE AND FF_EGL_INCLUDE AND FF_OSMESA_INCLUDE)
  set(FF_WITH_GL ON CACHE BOOL "Build the GL rasterizers")
else()
  set(FF_WITH_GL OFF CACHE BOOL "Build the GL rasterizers")
  message(WARNING "GL headers not found: building without the hemicube and single-plane methods")
endif()
if(FF_WITH_GL)
  set(FF_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/ff_shaders.h)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/generated)
  ff_embed_shaders(${FF_SHADER_HEADER} NAMES
    kItemBufferVert ${PROJECT_SOURCE_DIR}/shaders/item_buffer.vert
    kItemBufferFrag ${PROJECT_SOURCE_DIR}/shaders/item_buffer.frag
    kItemBufferCoincidentFrag ${PROJECT_SOURCE_DIR}/shaders/item_buffer_coincident.frag)
  ff_add_layer(raster_gl raster/gl ff::raster ${CMAKE_DL_LIBS})
  target_include_directories(ff_raster_gl PUBLIC ${FF_GLCOREARB_INCLUDE} ${FF_EGL_INCLUDE}
    PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_compile_definitions(ff_raster_gl PUBLIC FF_WITH_GL=1)
endif()

# exr: item-buffer dumps as OpenEXR. The only target that includes OpenEXR headers; needs no GL.
# Built when Debian's libopenexr-dev is present (scripts/setup.sh installs it).
find_package(OpenEXR CONFIG QUIET)
if(OpenEXR_FOUND)
  set(FF_WITH_EXR ON CACHE BOOL "Build the OpenEXR item-buffer dumps")
else()
  set(FF_WITH_EXR OFF CACHE BOOL "Build the OpenEXR item-buffer dumps")
  message(WARNING "OpenEXR not found: building without item-buffer dumps (dump, reduce, --dump-item-buffers)")
endif()
if(FF_WITH_EXR)
  ff_add_layer(exr exr ff::raster ff::io)
  target_link_libraries(ff_exr PRIVATE OpenEXR::OpenEXR OpenEXR::OpenEXRCore)
  target_compile_definitions(ff_exr PUBLIC FF_WITH_EXR=1)
endif()

# rays: Malley's method and contour+visibility, ray cast with Embree 3 (libembree-dev). Optional; on
# when Embree is found.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  set(FF_WITH_EMBREE ON CACHE BOOL "Build the ray-casting methods (Embree 3)")
else()
  set(FF_WITH_EMBREE OFF CACHE BOOL "Build the ray-casting methods (Embree 3)")
  message(WARNING "Embree 3 not found: building without the montecarlo and contour+visibility methods")
endif()
if(FF_WITH_EMBREE AND NOT embree_FOUND)
  message(FATAL_ERROR "FF_WITH_EMBREE is ON but Embree 3 was not found (libembree-dev: scripts/setup.sh)")
endif()
if(FF_WITH_EMBREE)
  ff_add_layer(rays rays ff::analytic)
  target_link_libraries(ff_rays PRIVATE embree)
  target_compile_definitions(ff_rays PUBLIC FF_WITH_EMBREE=1)
endif()

# The optional method layers, for the layers above that drive every built method.
set(FF_METHOD_LAYERS ff::analytic)
if(FF_WITH_GL)
  list(APPEND FF_METHOD_LAYERS ff::raster_gl)
endif()
if(FF_WITH_EMBREE)
  list(APPEND FF_METHOD_LAYERS ff::rays)
endif()

# view3d: what View3D 3.2 does with a .vs3 model around the integration.
ff_add_layer(view3d view3d ff::io ff::analytic)

# auto: the error and cost model and `--method auto`, planned over every built method.
ff_add_layer(auto auto ${FF_METHOD_LAYERS})

# methods: every method by name, as a MatrixMethod.
ff_add_layer(methods methods ff::auto ${FF_METHOD_LAYERS})

# study: the accuracy study (`formfactor study`), every built method against exact references.
ff_add_layer(study study ff::methods ff::io)
# The stiff suite's OBJ scenes (data/*.obj), found here when not under the working directory.
target_compile_definitions(ff_study PRIVATE FF_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

file(GLOB FF_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
# The full CLI, every built layer: the executable formfactor-full, which `formfactor` runs in its
# place (exec, the same arguments) for the commands that need GL, Embree, OpenEXR, HDF5, MPI or the
# study (cli/main.cpp).
add_executable(formfactor_full ${FF_CLI_SOURCES})
set_target_properties(formfactor_full PROPERTIES OUTPUT_NAME formfactor-full)
target_compile_definitions(formfactor_full PRIVATE FF_FULL_BUILD=1)
target_link_libraries(formfactor_full PRIVATE ff::study ff::view3d ff::solve ff::render ff::io CLI11::CLI11 ff_warnings)
if(FF_WITH_EXR)
  target_link_libraries(formfactor_full PRIVATE ff::exr)
endif()
if(FF_WITH_HDF5)
  target_link_libraries(formfactor_full PRIVATE ff::h5)
endif()
if(FF_WITH_MPI)
  target_link_libraries(formfactor_full PRIVATE ff::mpi)
endif()
add_dependencies(formfactor_full ff_layer_check)

# The executable: the light build (FF_LIGHT_BUILD), the layers that need no shared library but libpng,
# zlib and libquadmath (core, analytic, raster, io, view3d, solve, render; the methods layer without
# the GL, ray and auto methods), so a small run starts in a few milliseconds.
file(GLOB FF_METHODS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/methods/*.cpp)
add_library(ff_methods_light STATIC ${FF_METHODS_SOURCES})
target_compile_definitions(ff_methods_light PUBLIC FF_LIGHT_BUILD=1)
target_link_libraries(ff_methods_light PUBLIC ff::analytic PRIVATE ff_warnings)
add_dependencies(ff_methods_light ff_layer_check)
add_executable(formfactor ${FF_CLI_SOURCES})
target_link_libraries(formfactor PRIVATE ff_methods_light ff::view3d ff::solve ff::render ff::io CLI11::CLI11
                                         ff_warnings)
add_dependencies(formfactor ff_layer_check formfactor_full)
# Linked statically where the archives are there (libc6-dev, libpng-dev, zlib1g-dev and GCC's
# libquadmath.a; FF_STATIC_DEPS, cmake/FFDependencies.cmake): no shared object to map and relocate, no
# dynamic loader. A 2-surface view3d run: 4.4 ms task-clock and 198 page faults dynamically linked,
# 2.4 ms and 88 static (View3D 3.2: 2.2-2.5 ms, 81). Nothing is loaded at run time (the full build runs as
# a process of its own), so the static C library's dlopen caveats do not arise. Otherwise, and under
# the sanitizers (whose runtimes expect the shared libraries), dynamically linked, without PIE and with
# libstdc++ and libgcc linked in.
if(NOT FF_SANITIZE)
  set_target_properties(formfactor PROPERTIES FF_STATIC_DEPS ON)
  find_library(FF_LIBC_ARCHIVE NAMES libc.a)
  if(FF_LIBC_ARCHIVE AND FF_PNG_ARCHIVE AND FF_Z_ARCHIVE AND IS_ABSOLUTE "${FF_QUADMATH_ARCHIVE}")
    target_link_options(formfactor PRIVATE -static)
  else()
    target_link_options(formfactor PRIVATE -static-libstdc++ -static-libgcc -no-pie)
  endif()
endif()

# python: the module `formfactor` (pybind11), options -> method -> sinks -> NumPy arrays, as the CLI's
# compute and point; build/python/ holds it (PYTHONPATH=build/python). cmake/FFPython.cmake finds it.
if(FF_WITH_PYTHON)
  file(GLOB FF_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/*.cpp)
  # NO_EXTRAS: no LTO or stripping of the module (the libraries it links are built without LTO).
  pybind11_add_module(ff_python MODULE NO_EXTRAS ${FF_PYTHON_SOURCES})
  target_link_libraries(ff_python PRIVATE ff::methods ff::io ff_warnings)
  # The static libraries' symbols stay inside the module.
  target_link_options(ff_python PRIVATE -Wl,--exclude-libs,ALL)
  set_target_properties(ff_python PROPERTIES OUTPUT_NAME formfactor
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
  add_dependencies(ff_python ff_layer_check)
  install(TARGETS ff_python LIBRARY DESTINATION ${FF_PYTHON_INSTALL_DIR} COMPONENT python)
endif()
