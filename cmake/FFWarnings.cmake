# ff_warnings: an interface target with the project's warning set, linked privately by every formfactor
# target; errors when FF_WARNINGS_AS_ERRORS is on (CI).
add_library(ff_warnings INTERFACE)
target_compile_options(ff_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(FF_WARNINGS_AS_ERRORS)
  target_compile_options(ff_warnings INTERFACE -Werror)
endif()
