# Every dependency comes from Debian 12's packages (scripts/setup.sh installs them).
find_package(glm REQUIRED)          # libglm-dev
find_package(CLI11 REQUIRED)        # libcli11-dev
find_package(nlohmann_json 3 REQUIRED)  # nlohmann-json3-dev
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # libeigen3-dev (the radiosity solve, src/solve)
find_package(PNG REQUIRED)          # libpng-dev (the images of `render`, io/png_writer.h)
if(FF_BUILD_TESTS)
  find_package(GTest REQUIRED)      # googletest / libgtest-dev
endif()
if(FF_BUILD_BENCH)
  find_package(benchmark QUIET)     # libbenchmark-dev (optional: bench drivers work without it)
endif()
