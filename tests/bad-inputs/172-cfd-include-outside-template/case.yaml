# The template's 0/U includes the body's entry from a file beside the template, which no
# case copies.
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
