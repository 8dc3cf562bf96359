# Step 1 with real CFD: OpenFOAM (Debian's v1912) cases of a small box "fuselage", written, run
# and collected by jettison cfd, then two polars from the same six runs: the body's own force
# polar and the difference vector (how the body bends the flow) at a side mount point.
#   jettison cfd setup case.yaml && jettison cfd run case.yaml -j 2 && jettison cfd collect case.yaml
# Coarse and laminar (60 iterations, 20k cells): it shows the process, its numbers are not
# converged engineering data. Keys: docs/cfd.md and docs/polar.md.
cfd:
  template: template              # system/, constant/, 0.orig/; the mesh is made below
  work_dir: cases
  angles:                         # alpha, beta (deg) of the fuselage's inflow
    - [0, 0]
    - [10, 0]
    - [-10, 0]
    - [0, 20]
    - [0, -20]
    - [20, 10]
  speed: 10 m/s
  density: 1.225 kg/m3
  cfd_axes: [aft, right, up]      # the mesh: x from the nose aft, y right, z up
  farfield: farfield
  patches: [body]
  cofr: [0, 0, 0]                 # the forces' moment point: the body's centre
  probes:
    - [0.2, 0.45, -0.35]          # the mount point: right of and below the body (CFD axes)
  iterations: 60
  mesh:
    commands:
      - [blockMesh]
      - [topoSet]
      - [subsetMesh, bodyCells, -patch, body, -overwrite]
      - [foamDictionary, constant/polyMesh/boundary, -entry, entry0/body/type, -set, wall]

polars:
  body:
    source:
      angles: cases/angles.csv    # written by jettison cfd collect
      format: openfoam
      function_object: jettisonForces
    average: {last: 20}
    cfd_axes: [aft, right, up]
    reference:
      velocity: 10 m/s
      density: 1.225 kg/m3
      area: 0.25 m2               # the body's cross-section
      length: 2 m
      moment_point: [0, 0, 0]
    symmetry: xz                  # the box is left/right symmetric
    method: kriging
    output: body.h5
  mount:
    kind: difference-vector
    source:
      angles: cases/angles.csv
      function_object: jettisonProbes
      point: [0.2, 0.45, -0.35]   # m, CFD axes: must be one of cfd.probes
    average: {last: 20}
    cfd_axes: [aft, right, up]    # here: where the CFD axes point on the helicopter
    reference:
      velocity: 10 m/s
    symmetry: none                # the point is off the x-z plane
    method: kriging
    output: mount.h5
