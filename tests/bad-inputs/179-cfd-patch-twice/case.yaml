# The template's 0/U names the far-field patch outlet twice, the second entry fixing the
# inflow at 10 degrees (as a hand edit appended to a saved case might).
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
