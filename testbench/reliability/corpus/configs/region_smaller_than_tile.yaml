# A screen region of 8 x 8 pixels cannot hold one 16 x 16 tile.
region:
  width: 8
  height: 8
