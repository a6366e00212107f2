# A misspelt key: bandwith for bandwidth.
ring:
  bandwith: 8 Gb/s
