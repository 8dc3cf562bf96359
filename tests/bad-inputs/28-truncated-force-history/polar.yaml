# A polar from OpenFOAM cases listed in angles.csv (docs/polar.md)
polar:
  name: store
  source:
    angles: angles.csv
    format: openfoam
    function_object: forces
    part: total
  cfd_axes: [aft, right, up]
  reference:
    velocity: 40 m/s
    density: 1.225 kg/m3
    area: 0.19635 m2
    length: 2.5 m
    cfd_moment_point: [0, 0, 0]
    moment_point: [1.2 m, 0 m, 0 m]
  method: linear
  grid_step: 30 deg
