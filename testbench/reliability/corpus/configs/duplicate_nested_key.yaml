# The same key twice inside a section.
ring:
  bandwidth: 8 Gb/s
  bandwidth: 16 Gb/s
