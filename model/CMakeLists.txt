# The WarpEngine model: plain-C++ parts first (no SystemC), then the SystemC modules.
add_subdirectory(config)
add_subdirectory(analytic)
add_subdirectory(ibrw)
