# A keyframe path needs two keyframes to go anywhere.
name: one_keyframe
generator: {name: box, scale: 0.1}
paths:
  - name: typ
    keyframes:
      - {t: 0 s, eye: [0, -3, 0.5], target: [0, 0, 0.5]}
