timing:
  mode: given
  offset_s: -0.008
  drift_ppm: 40
  max_offset_s: 0.2
  window_s: 10
moving: {enabled: true, every_s: 0.2, time_sigma_s: 0.002}
