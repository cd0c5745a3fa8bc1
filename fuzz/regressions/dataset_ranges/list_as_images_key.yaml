dataset:
  images: {[size]: [1, 2]}
