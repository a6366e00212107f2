# A section given a value instead of its keys.
ring: 8 Gb/s
