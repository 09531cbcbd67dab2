# FF_SANITIZE: AddressSanitizer and UBSan on every target (scripts/sanitize.sh). A UBSan report stops
# the program, so a test cannot pass over one.
# FF_FUZZ (clang only): the libraries instrumented for libFuzzer as well, and the fuzz targets in
# tests/fuzz/ linked with its driver (scripts/fuzz.sh).
if(FF_SANITIZE AND FF_FUZZ)
  message(FATAL_ERROR "FF_SANITIZE and FF_FUZZ are separate builds (build-asan, build-fuzz): pick one")
endif()
set(FF_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
if(FF_SANITIZE)
  add_compile_options(${FF_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()
if(FF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FF_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link ${FF_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()
