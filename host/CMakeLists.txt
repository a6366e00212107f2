# The host model: tile selection, binning, allocation, tile-cache directory, streaming (issue 5).
