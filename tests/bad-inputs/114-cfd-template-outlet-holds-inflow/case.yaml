# A template like OpenFOAM's airFoil2D tutorial saved by a GUI: the outlet keeps the
# tutorial's own freestream (8 deg) while only the inlet is named as the far field, so every
# case would have its own angle at the inlet and 8 deg at the outlet.
cfd:
  template: template
  work_dir: cases
  angles: [[0, 0], [10, 0]]
  speed: 10 m/s
  density: 1.225 kg/m3
  cfd_axes: [aft, up, left]
  farfield: inlet
  patches: [body]
  cofr: [0, 0, 0]
  iterations: 60
