dataset:
  ranges:
    operator.dwell_s: {[uniform]: [0, 1]}
