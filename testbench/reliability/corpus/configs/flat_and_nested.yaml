# One key given dotted and nested: two values for ring.bandwidth.
ring.bandwidth: 8 Gb/s
ring:
  bandwidth: 16 Gb/s
