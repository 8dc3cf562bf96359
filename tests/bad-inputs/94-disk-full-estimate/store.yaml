# a body of revolution for Jorgensen's method (docs/estimate.md)
store:
  length: 3 m
  diameter: 0.5 m
aero:
  axial_force: 0.15
