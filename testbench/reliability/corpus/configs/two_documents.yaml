# Two YAML documents: everything after the --- would be dropped.
nodes: 2
---
nodes: 8
