description: >
  A 6 m/s wind from the west (blowing towards +x) with moderate Dryden turbulence (W20 = 6 m/s:
  sigma_w 0.6 m/s, sigma_u 1.2 m/s at the 10 ft floor of the low-altitude model).
wind:
  mean: [6.0, 0.0, 0.0]   # m/s, world ENU, where the air goes
  turbulence_w20: 6.0     # m/s
  seed: 1
