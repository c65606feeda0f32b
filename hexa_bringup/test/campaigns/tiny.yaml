# The campaign tests' tiny campaign: 2 controllers x 2 masses = 4 short cases.
description: tiny test campaign
seed: 7
scenarios: [step.yaml]
controllers: [di, pid]
parameters:
  mass_scale: {values: [1.0, 1.2]}
  inertia_scale: 1.1
success:
  final_window: 0.3
