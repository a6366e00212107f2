# A bandwidth in seconds.
ring:
  bandwidth: 8 s
