# The same key twice: one of the two would be taken silently.
nodes: 2
nodes: 8
