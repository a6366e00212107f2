# The llvmpipe peer (bench_peer): built only when OpenGL and EGL (libgl-dev, libegl-dev)
# are present; scripts/bench installs them, with Mesa's llvmpipe, before it builds this.
find_package(OpenGL COMPONENTS OpenGL EGL)
if(NOT (OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND))
  message(STATUS "bench/peer: no OpenGL/EGL development files: bench_peer is not built")
  return()
endif()
find_package(Threads REQUIRED)

we_library(we_peer SOURCES gl_peer.cpp DEPS we_ibrw OpenGL::OpenGL OpenGL::EGL fmt::fmt ${CMAKE_DL_LIBS})

add_executable(bench_peer main.cpp)
target_compile_options(bench_peer PRIVATE ${WE_WARNINGS})
target_link_libraries(bench_peer PRIVATE we_peer we_host we_scenes we_config CLI11::CLI11 fmt::fmt Threads::Threads)

we_test(test_peer SOURCES test_peer.cpp DEPS we_peer we_ibrw)
