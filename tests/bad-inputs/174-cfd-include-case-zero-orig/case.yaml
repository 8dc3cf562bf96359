# The template ships 0.orig/ (no 0/), and its U includes a file through $FOAM_CASE/0.orig/,
# which the cases have as 0/.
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
