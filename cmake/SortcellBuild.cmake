# Output folders mirror the install layout, so the kernel finds its plugins
# the same way in the build tree and after `cmake --install`.
set(SORTCELL_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/sortcell/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_library(sortcell_warnings INTERFACE)
target_compile_options(sortcell_warnings INTERFACE -Wall -Wextra -Wpedantic)

# SORTCELL_SANITIZE: OFF, address (ASan + UBSan; ON means the same) or thread (TSan).
# Sanitized builds compile at -O1 with line tables only (-g1): the reports keep file and
# line, and the PCL-heavy files compile 2.5x faster than at -O2 -g (global_recogniser.cpp
# under ASan: 145 -> 58 s of CPU).
if(SORTCELL_SANITIZE)
  add_compile_options(-O1 -g1)
endif()
if(SORTCELL_SANITIZE STREQUAL "thread")
  # -Wno-tsan: Boost.Asio's thread pool (the global recogniser's) adds
  # atomic_thread_fence around its handlers, which TSan does not model and GCC warns
  # of; the pool's mutex-guarded queue orders the handlers for TSan anyway.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
  add_link_options(-fsanitize=thread)
elseif(SORTCELL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen stops trusting malloc's 16-byte alignment and frees through its own
  # offset header; PCL's uninstrumented libraries allocate clouds the plain way, so a
  # cloud made there and freed here would be freed wrongly. Keep the libraries' scheme.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# sortcell_target_defaults(<target>): the project's warnings on one of its own targets.
function(sortcell_target_defaults target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:sortcell_warnings>)
endfunction()
