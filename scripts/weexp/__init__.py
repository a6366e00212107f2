"""Experiments on warpengine-sim: sweep files, the sweep runner and its results, the paper report."""
