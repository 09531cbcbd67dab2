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

# ff::itembuffer: item-buffer layouts, delta form-factor tables, reduction and the CPU reference
# rasterizer. No GL: the GL renderers fill its buffers, everything else reads them.
file(GLOB FF_ITEMBUFFER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/raster/*.cpp)
add_library(ff_itembuffer STATIC ${FF_ITEMBUFFER_SOURCES})
add_library(ff::itembuffer ALIAS ff_itembuffer)
target_link_libraries(ff_itembuffer PUBLIC ff::core PRIVATE ff_warnings)

add_executable(formfactor cli/main.cpp cli/commands.cpp)
target_link_libraries(formfactor PRIVATE ff::core ff::itembuffer CLI11::CLI11 ff_warnings)
