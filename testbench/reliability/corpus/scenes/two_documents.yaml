# Two YAML documents: the paths after the --- would be dropped.
name: two_documents
generator: {name: box, scale: 0.1}
---
paths:
  - name: typ
    keyframes:
      - {t: 0 s, eye: [0, -3, 0], target: [0, 0, 0]}
      - {t: 1 s, eye: [0, -2, 0], target: [0, 0, 0]}
