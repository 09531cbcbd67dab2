# ff::core: scene, geometry, analytic kernels, quadrature, assembly, readers and writers. No GL, no EXR.
file(GLOB FF_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/analytic/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(ff_core STATIC ${FF_CORE_SOURCES})
add_library(ff::core ALIAS ff_core)
target_include_directories(ff_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ff_core PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads quadmath
  PRIVATE ff_warnings)
target_compile_definitions(ff_core PUBLIC FF_VERSION="${PROJECT_VERSION}")
# quadmath.h lives in GCC's own include folder, which clang (the fuzz build) does not search; after
# every other folder, so clang's own intrinsics headers still win.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  execute_process(COMMAND gcc -print-file-name=include OUTPUT_VARIABLE FF_GCC_INCLUDE
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT EXISTS ${FF_GCC_INCLUDE}/quadmath.h)
    message(FATAL_ERROR "quadmath.h not found in GCC's include folder '${FF_GCC_INCLUDE}' (gcc, libgcc-12-dev)")
  endif()
  target_compile_options(ff_core PUBLIC -idirafter ${FF_GCC_INCLUDE})
endif()

# ff::itembuffer: item-buffer layouts, delta form-factor tables, reduction and the CPU reference
# rasterizer. No GL: the GL renderers fill its buffers, everything else reads them.
file(GLOB FF_ITEMBUFFER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/raster/*.cpp)
add_library(ff_itembuffer STATIC ${FF_ITEMBUFFER_SOURCES})
add_library(ff::itembuffer ALIAS ff_itembuffer)
target_link_libraries(ff_itembuffer PUBLIC ff::core PRIVATE ff_warnings)

# ff::raster: headless GL (EGL, OSMesa, both opened at run time) and the item-buffer renderer. The
# only target that includes GL headers; built when the headers are present (scripts/setup.sh installs them).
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
  file(GLOB FF_RASTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/raster/gl/*.cpp)
  add_library(ff_raster STATIC ${FF_RASTER_SOURCES})
  add_library(ff::raster ALIAS ff_raster)
  target_include_directories(ff_raster PUBLIC ${FF_GLCOREARB_INCLUDE} ${FF_EGL_INCLUDE}
    PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(ff_raster PUBLIC ff::itembuffer ${CMAKE_DL_LIBS} PRIVATE ff_warnings)
  target_compile_definitions(ff_raster PUBLIC FF_WITH_GL=1)
endif()

# ff::exr: item-buffer dumps as OpenEXR (io/exr). The only target that includes OpenEXR headers; needs
# no GL. Built when Debian's libopenexr-dev is present (scripts/setup.sh installs it).
find_package(OpenEXR CONFIG QUIET)
if(OpenEXR_FOUND)
  set(FF_WITH_EXR ON CACHE BOOL "Build the OpenEXR item-buffer dumps")
else()
  set(FF_WITH_EXR OFF CACHE BOOL "Build the OpenEXR item-buffer dumps")
  message(WARNING "OpenEXR not found: building without item-buffer dumps (dump, reduce, --dump-item-buffers)")
endif()
if(FF_WITH_EXR)
  add_library(ff_exr STATIC ${CMAKE_CURRENT_SOURCE_DIR}/io/exr/item_buffer_exr.cpp)
  add_library(ff::exr ALIAS ff_exr)
  target_link_libraries(ff_exr PUBLIC ff::itembuffer PRIVATE OpenEXR::OpenEXR OpenEXR::OpenEXRCore ff_warnings)
  target_compile_definitions(ff_exr PUBLIC FF_WITH_EXR=1)
endif()

# ff::rays: Malley's method and visibility sampling, ray cast with Embree 3 (libembree-dev). Optional;
# on when Embree is found. ff::core does not link it.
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
  file(GLOB FF_RAYS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mc/*.cpp)
  add_library(ff_rays STATIC ${FF_RAYS_SOURCES})
  add_library(ff::rays ALIAS ff_rays)
  target_link_libraries(ff_rays PUBLIC ff::core PRIVATE embree ff_warnings)
  target_compile_definitions(ff_rays PUBLIC FF_WITH_EMBREE=1)
endif()

# ff::study: the accuracy study (`formfactor study`), every method that is built against exact references.
file(GLOB FF_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cpp)
add_library(ff_study STATIC ${FF_STUDY_SOURCES})
add_library(ff::study ALIAS ff_study)
target_link_libraries(ff_study PUBLIC ff::core PRIVATE ff_warnings)
# The stiff suite's OBJ scenes (data/*.obj), found here when not under the working directory.
target_compile_definitions(ff_study PRIVATE FF_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
if(FF_WITH_GL)
  target_link_libraries(ff_study PUBLIC ff::raster)
endif()
if(FF_WITH_EMBREE)
  target_link_libraries(ff_study PUBLIC ff::rays)
endif()

add_executable(formfactor cli/main.cpp cli/commands.cpp)
target_link_libraries(formfactor PRIVATE ff::core ff::itembuffer ff::study CLI11::CLI11 ff_warnings)
if(FF_WITH_GL)
  target_link_libraries(formfactor PRIVATE ff::raster)
endif()
if(FF_WITH_EXR)
  target_link_libraries(formfactor PRIVATE ff::exr)
endif()
if(FF_WITH_EMBREE)
  target_link_libraries(formfactor PRIVATE ff::rays)
endif()
