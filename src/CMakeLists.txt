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

add_executable(formfactor cli/main.cpp cli/commands.cpp)
target_link_libraries(formfactor PRIVATE ff::core CLI11::CLI11 ff_warnings)
