# The host model: binning, allocation, tile-cache directory (tile selection and streaming to come).
we_library(we_host SOURCES region_grid.cpp allocation.cpp tile_cache_directory.cpp DEPS we_config fmt::fmt)
