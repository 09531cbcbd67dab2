#!/usr/bin/env bash
# Installs the Debian 12 packages formfactor needs. Idempotent: installs only what is missing and runs
# `apt-get update` only then. Run as root on a fresh machine.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config   # toolchain (g++ 12, CMake 3.25)
  libglm-dev libcli11-dev nlohmann-json3-dev     # core and CLI
  libeigen3-dev                                  # the radiosity solve (dense LU, BiCGSTAB)
  libpng-dev                                     # the PNG images of `formfactor render`
  googletest libgtest-dev libbenchmark-dev       # tests and benchmarks
  libegl-dev libgl-dev libosmesa6-dev            # GL headers (EGL, glcorearb.h, OSMesa)
  libegl-mesa0 libgl1-mesa-dri libosmesa6        # Mesa llvmpipe: headless GL for the hemicube and CI
  libopenexr-dev openexr                         # EXR item-buffer dumps (and exrheader for people)
  libembree-dev                                  # Embree 3 ray casting (Monte Carlo, visibility)
  libhdf5-dev hdf5-tools python3-h5py            # streamed .h5 output; h5dump and h5py read it in tests
  python3-vtk9                                   # VTK's own reader checks the .vtu output in tests
  libopenmpi-dev openmpi-bin                     # mpirun -np K formfactor compute (row blocks over ranks)
  pybind11-dev python3-dev python3-numpy         # the Python module (import formfactor)
  python3-scipy python3-pytest                   # its sparse results and its tests
  gnuplot-nox                                    # accuracy study plots (pngcairo, svg terminals)
  clang libclang-rt-dev                          # fuzz build (scripts/fuzz.sh): libFuzzer, ASan, UBSan runtimes
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
if [[ $(id -u) -ne 0 ]]; then
  echo "setup: these packages are missing and installing them needs root: ${missing[*]}" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
