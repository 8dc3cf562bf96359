# The example store's aerodynamic polar (step 1): a 2.5 m x 0.5 m fuel tank.
# 40 CFD cases on one side of the tank (beta >= 0), mirrored about its x-z plane.
# Every key is described in docs/polar.md; paths are relative to this file.
polar:
  name: tank
  source:
    angles: angles.csv            # case_dir,alpha_deg,beta_deg
    format: openfoam              # openfoam.com force.dat/moment.dat (v1912 here)
    function_object: forces1
    part: total
  average:
    last: 50                      # rows at the end of each history
  cfd_axes: [aft, right, up]      # the mesh: x from the nose aft, y right, z up
  reference:
    velocity: 40 m/s              # freestream of the CFD runs
    density: 1.225 kg/m3
    area: 0.19635 m2              # pi D^2 / 4
    length: 2.5 m
    cfd_moment_point: [0, 0, 0]   # OpenFOAM's CofR: the nose (mesh axes, m)
    moment_point: [1.2 m, 0 m, 0 m] # the tank's c.g. (mesh axes)
  symmetry: xz
  method: kriging
  kriging:
    trend: constant
    correlation: matern52
    multistart: 8
  grid_step: 5 deg
  output: tank.h5
