# An unclosed flow list.
nodes: [4
