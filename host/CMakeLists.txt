# The host model: selection, pre-transformation, binning, allocation, tile-cache directory, the
# frame's job for the engine, and the image detail's region renderer.
we_library(we_host
  SOURCES region_grid.cpp allocation.cpp tile_selection.cpp tile_cache_directory.cpp tile_records.cpp host_model.cpp frame_renderer.cpp bank_loads.cpp
  DEPS we_config we_contract we_ibrw we_scenes fmt::fmt)
