# A list where one value belongs.
nodes: [4, 8]
