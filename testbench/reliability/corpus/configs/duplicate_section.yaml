# A section twice: YAML keeps both maps, a reader would take one of them.
ring:
  bandwidth: 8 Gb/s
ring:
  hop_latency: 20 ns
