"""The paper's printed numbers (Popescu et al., "Sort-First Parallelism for Image-Based Rendering"),
copied from its text, table by table, for the report to put beside ours.

Scene names map the paper's to ours: Eurotown -> town, Kamov -> helicopter, Reading room -> room.
"""

SCENES = {"town": "Eurotown", "helicopter": "Kamov", "room": "Reading room"}

# The resolutions the paper names, in pixels (the simulator's output.resolution names).
RESOLUTIONS = {"VGA": (720, 486), "XVGA": (1280, 1024), "HDTV": (2000, 1000)}


def resolution_size(res):
    """(width, height) in pixels of an output.resolution: a name above, else WxH."""
    w, h = RESOLUTIONS.get(res) or res.split("x")
    return int(w), int(h)

# Section 3.1, first table (VGA 720x486, 128x128 regions): (scene, mode) -> (sel. tiles, overlap, error %).
EFFICIENCY = {
    ("town", "vfc"): (17056, 1.330, 8.16),
    ("town", "vfcts"): (17022, 1.283, 4.92),
    ("town", "oc"): (4224, 1.341, 5.60),
    ("helicopter", "vfc"): (9121, 2.650, 50.50),
    ("helicopter", "vfcts"): (9108, 1.505, 12.81),
    ("helicopter", "oc"): (2737, 1.82, 22.88),
    ("room", "vfc"): (6246, 1.219, 5.73),
    ("room", "vfcts"): (6245, 1.218, 5.63),
    ("room", "oc"): (4756, 1.237, 5.68),
}

# Section 3.1, second table (Eurotown, a shorter path): (resolution, mode) -> (sel. tiles, tiles/pixel, overlap, error %).
RESOLUTION = {
    ("VGA", "vfc"): (14031, 0.0400, 1.318, 7.00),
    ("VGA", "vfcts"): (14002, 0.0400, 1.283, 4.94),
    ("VGA", "oc"): (4243, 0.0121, 1.324, 5.53),
    ("XVGA", "vfc"): (49890, 0.0380, 1.345, 7.04),
    ("XVGA", "vfcts"): (49872, 0.0380, 1.316, 4.97),
    ("XVGA", "oc"): (12619, 0.0096, 1.334, 5.96),
    ("HDTV", "vfc"): (74679, 0.0373, 1.431, 11.56),
    ("HDTV", "vfcts"): (74603, 0.0373, 1.364, 7.14),
    ("HDTV", "oc"): (21696, 0.0109, 1.377, 7.94),
}

# Appendix 1 (VGA, 4 nodes, static interleaved allocation, tiles dropped when unused for a frame):
# (scene, mode) -> (host avg, host max, nodes avg, nodes max) tiles a frame.
APPENDIX1 = {
    ("helicopter", "vfc"): (920, 1662, 1116, 2057),
    ("helicopter", "oc"): (182, 207, 209, 254),
    ("town", "vfc"): (38, 152, 178, 387),
    ("town", "oc"): (117, 147, 109, 158),
    ("room", "vfc"): (14, 21, 124, 171),
    ("room", "oc"): (39, 53, 92, 137),
}

# Appendix 2 (Eurotown): (resolution, path, mode) -> (host avg, host max, nodes avg, nodes max) tiles a frame.
APPENDIX2 = {
    ("VGA", "typ", "vfc"): (38, 152, 178, 387),
    ("VGA", "typ", "oc"): (117, 147, 109, 158),
    ("VGA", "rot", "vfc"): (235, 555, 1629, 2165),
    ("VGA", "rot", "oc"): (206, 287, 477, 607),
    ("XVGA", "typ", "vfc"): (95, 257, 1638, 3359),
    ("XVGA", "typ", "oc"): (275, 342, 592, 864),
    ("XVGA", "rot", "vfc"): (761, 1709, 9952, 11655),
    ("XVGA", "rot", "oc"): (500, 725, 2498, 2879),
    ("HDTV", "typ", "vfc"): (127, 381, 2614, 3607),
    ("HDTV", "typ", "oc"): (441, 509, 1121, 1355),
    ("HDTV", "rot", "vfc"): (980, 2489, 23077, 27325),
    ("HDTV", "rot", "oc"): (618, 996, 5458, 5975),
}

# Section 3.3, first table (VGA): (scene, mode, nodes) -> (imbalance tiles, imbalance time, sustained fps).
LOADBALANCE = {
    ("town", "vfc", 4): (1.315, 1.358, 12),
    ("town", "vfc", 9): (3.09, 2.52, 20),
    ("town", "oc", 4): (1.36, 1.15, 47),
    ("town", "oc", 9): (2.25, 2.34, 80),
    ("helicopter", "vfc", 4): (1.83, 1.89, 2),
    ("helicopter", "vfc", 9): (5.36, 5.32, 2),
    ("helicopter", "oc", 4): (1.22, 1.36, 7),
    ("helicopter", "oc", 9): (1.76, 3.86, 12),
    ("helicopter", "oc", 24): (8.16, 10.62, 19),
    ("room", "vfc", 4): (2.02, 1.90, 26),
    ("room", "vfc", 9): (2.85, 3.09, 47),
    ("room", "oc", 4): (1.68, 1.62, 35),
    ("room", "oc", 9): (2.34, 3.62, 70),
}

# Section 3.3, second table (Eurotown): (resolution, mode, nodes) -> (imbalance tiles, imbalance time, sustained fps).
LOADBALANCE_HIRES = {
    ("XVGA", "vfc", 16): (2.33, 2.75, 9),
    ("XVGA", "vfc", 30): (7.34, 8.34, 14),
    ("XVGA", "oc", 16): (2.73, 3.24, 42),
    ("XVGA", "oc", 30): (6.35, 5.85, 65),
    ("HDTV", "vfc", 16): (1.50, 1.83, 6),
    ("HDTV", "vfc", 32): (1.76, 2.75, 8),
    ("HDTV", "oc", 16): (2.18, 1.96, 23),
    ("HDTV", "oc", 32): (2.76, 4.68, 29),
}

# Section 3.3, text: greedy allocation every frame, Eurotown HDTV OC: nodes -> (time imbalance, sustained fps),
# and the maximum node-to-node tiles a frame it caused (26,594).
GREEDY = {16: (1.031, 30), 32: (1.689, 38)}
GREEDY_MAX_PEER_TILES = 26594
