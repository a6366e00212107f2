# More nodes than the ring takes.
nodes: 5000
