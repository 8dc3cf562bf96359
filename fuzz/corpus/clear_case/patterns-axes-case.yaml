# mesh entries with part patterns, named axes (one a reflection) and a unit (docs/clearance.md)
clearance:
  helicopter:
    - {file: meshes/fuselage.stl, axes: [aft, up, left], units: mm, include: ["*"]}
    - {file: meshes/side_pylon.stl, name: pylon, axes: [forward, left, down],
       include: ["c*", "?ube"]}
    - {file: meshes/fin.stl, axes: {matrix: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]}, scale: 1 m}
  store: {file: meshes/tank.stl, axes: [forward, right, down]}
  margin: 0.1 m
