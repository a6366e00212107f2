# A word where a whole number belongs.
nodes: four
