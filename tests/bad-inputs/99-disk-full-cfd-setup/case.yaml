# A small cfd job: the template of examples/fuselage-cfd (without its blockMesh and topoSet
# dictionaries) on a stand-in mesh (template/constant/polyMesh/boundary, the patches only), two
# cases.
cfd:
  template: template
  work_dir: cases
  angles: [[0, 0], [10, 0]]
  speed: 10 m/s
  density: 1.225 kg/m3
  cfd_axes: [aft, right, up]
  farfield: farfield
  patches: [body]
  cofr: [0, 0, 0]
  iterations: 60
