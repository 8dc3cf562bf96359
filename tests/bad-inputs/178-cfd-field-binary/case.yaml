# The template's 0/U is written in binary (writeFormat binary): a NUL byte in its body's
# value.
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
