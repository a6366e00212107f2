# Two blocks of the town and a short drive across the boundary of cells c0_0 and c1_0 (x = 35): the
# camera's cell changes between two frames, and 4 of its 8 panoramas with it.
name: town_transition
generator: {name: town, blocks: 2, scale: 0.25}
paths:
  - name: typ
    keyframes:
      - {t: 0 s, eye: [31, -4, 4], target: [60, -4, 3]}
      - {t: 0.2 s, eye: [39, -4, 4], target: [68, -4, 3]}
