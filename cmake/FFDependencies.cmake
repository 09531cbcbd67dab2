# Every dependency comes from Debian 12's packages (scripts/setup.sh installs them).
find_package(glm REQUIRED)          # libglm-dev
find_package(CLI11 REQUIRED)        # libcli11-dev
find_package(nlohmann_json 3 REQUIRED)  # nlohmann-json3-dev
find_package(Threads REQUIRED)
if(FF_BUILD_TESTS)
  find_package(GTest REQUIRED)      # googletest / libgtest-dev
endif()
if(FF_BUILD_BENCH)
  find_package(benchmark QUIET)     # libbenchmark-dev (optional: bench drivers work without it)
endif()
