# A 50 ms quantum at 30 Hz (33.3 ms a frame): the decoupled processes would skip whole frames.
sim:
  quantum: 50 ms
