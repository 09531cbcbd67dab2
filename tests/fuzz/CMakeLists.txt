# libFuzzer targets, one per reader (FF_FUZZ=ON, clang; scripts/fuzz.sh builds and runs them). Seed
# corpora are in corpus/<reader>/.
function(ff_add_fuzz_target name source)  # extra arguments: the libraries the reader needs
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARGN} ff_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(ff_fuzz ${name})
endfunction()

add_custom_target(ff_fuzz)
ff_add_fuzz_target(ff_fuzz_obj obj_fuzz.cpp ff::io)
ff_add_fuzz_target(ff_fuzz_vs3 vs3_fuzz.cpp ff::io)
ff_add_fuzz_target(ff_fuzz_stl stl_fuzz.cpp ff::io)
ff_add_fuzz_target(ff_fuzz_bc bc_fuzz.cpp ff::solve)
ff_add_fuzz_target(ff_fuzz_materials materials_fuzz.cpp ff::render)
if(FF_WITH_EXR)
  ff_add_fuzz_target(ff_fuzz_exr exr_fuzz.cpp ff::exr ff::io)
endif()
