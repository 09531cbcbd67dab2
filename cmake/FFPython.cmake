# The Python module (src/python, `import formfactor`): pybind11 and NumPy from Debian (pybind11-dev,
# python3-dev, python3-numpy), for Debian's /usr/bin/python3 where it exists (a python3 earlier on PATH,
# such as pyenv's, may lack them; -DPython3_EXECUTABLE=... picks another). On when they are found
# (FF_WITH_PYTHON); off under the sanitizers and the fuzz build, whose runtimes a plain interpreter
# does not load. With it the static libraries are built position-independent, so the module can link
# them, without semantic interposition, so calls inside a library still inline as in the executable.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
endif()
if(FF_SANITIZE OR FF_FUZZ)
  set(FF_WITH_PYTHON OFF CACHE BOOL "Build the Python module (pybind11, NumPy)")
else()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(FF_WITH_PYTHON ON CACHE BOOL "Build the Python module (pybind11, NumPy)")
  else()
    set(FF_WITH_PYTHON OFF CACHE BOOL "Build the Python module (pybind11, NumPy)")
    message(WARNING "pybind11 or Python 3 with NumPy not found: building without the Python module "
                    "(pybind11-dev python3-dev python3-numpy: scripts/setup.sh)")
  endif()
endif()
if(FF_WITH_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "FF_WITH_PYTHON is ON but pybind11 or Python 3 with NumPy was not found "
                        "(pybind11-dev python3-dev python3-numpy: scripts/setup.sh)")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
  # Where `cmake --install` puts the module: the interpreter's own site-packages by default (a relative
  # path is under CMAKE_INSTALL_PREFIX).
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE FF_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(FF_PYTHON_INSTALL_DIR ${FF_PYTHON_SITE} CACHE PATH "Where cmake --install puts the Python module")
endif()
