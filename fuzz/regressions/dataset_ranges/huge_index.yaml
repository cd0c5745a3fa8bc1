dataset:
  ranges:
    robots.99999999999999999999.sampling.latency_s: {uniform: [0, 0.01]}
