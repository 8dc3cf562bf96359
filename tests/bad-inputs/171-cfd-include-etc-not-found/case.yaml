# The template's 0/U reads caseDicts/setConstraintTypes from OpenFOAM's etc folder, and
# WM_PROJECT_DIR names a folder that has none.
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
  environment:
    WM_PROJECT_DIR: /nonexistent-openfoam
