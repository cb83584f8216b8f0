dar:
  epsilon: 0.25
lock: {lock_confidence: 0.8}
narrow:
  enabled: false
