# A path keyframe whose eye is infinitely far.
name: nan_keyframe
generator: {name: box, scale: 0.1}
paths:
  - name: typ
    keyframes:
      - {t: 0 s, eye: [0, -3, .inf], target: [0, 0, 0.5]}
      - {t: 1 s, eye: [0, -3, 0.5], target: [0, 0, 0.5]}
