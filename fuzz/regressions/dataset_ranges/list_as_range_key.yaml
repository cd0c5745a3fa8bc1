dataset:
  ranges:
    [a]: {uniform: [0, 1]}
