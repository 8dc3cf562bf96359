# A small case: the Puma data set, a 1.5 m box store whose inertia is from_mesh, but no
# clearance: section, so no store mesh to take it from; one flight state.
helicopter:
  data: @DATA@/helicopters/puma.yaml
store:
  mass: 100 kg
  inertia: from_mesh
  polar: store.h5
  mount:
    position: [0 m, 1.3 m, 0.8 m]
    attitude: [0 deg, 0 deg, 0 deg]
  release:
    delay: 0.05 s
simulation:
  duration: 0.3 s
  rate: 50 Hz
envelope:
  series:
    - name: one
      V: [60 kt]
      R: [0 ft/min]
      S: [0 deg]
      T: [ISA]
      A: [0 ft]
