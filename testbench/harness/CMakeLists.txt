# Where host and engine are wired together: the engine's measured subsample spreads, read from the
# host's frames.
we_library(we_harness SOURCES subsample_spreads.cpp DEPS we_host we_engine we_ibrw we_config)
