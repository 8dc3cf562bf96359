# The template's 0/U has no entry for the mesh's patch body.
cfd:
  template: template
  work_dir: cases
  angles: [[0, 0], [10, 0]]
  speed: 10 m/s
  density: 1.225 kg/m3
  cfd_axes: [aft, up, left]
  farfield: [inlet, outlet]
  patches: [body]
  iterations: 60
