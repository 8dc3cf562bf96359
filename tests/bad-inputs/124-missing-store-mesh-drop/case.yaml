# A small case: the Puma data set, a 1.5 m box store 5 cm under the right of two box pylons
# (its mount part) on a box fuselage, the polar built from samples.csv (jettison polar build
# --samples samples.csv --method linear --step 30 -o store.h5), one flight state.
helicopter:
  data: @DATA@/helicopters/puma.yaml
store:
  mass: 100 kg
  inertia: {ixx: 1.5 kg m2, iyy: 19 kg m2, izz: 19 kg m2}
  polar: store.h5
  mount:
    position: [0 m, 1.3 m, 0.8 m]
    attitude: [0 deg, 0 deg, 0 deg]
  release:
    delay: 0.05 s
simulation:
  duration: 0.3 s
  rate: 50 Hz
clearance:
  helicopter:
    - {file: fuselage.stl, name: fuselage}
    - {file: pylon_right.stl, name: pylon_right}
    - {file: pylon_left.stl, name: pylon_left}
  store: {file: store.stl}
  margin: 0.1 m
  mount: {part: pylon_right}
envelope:
  series:
    - name: one
      V: [60 kt]
      R: [0 ft/min]
      S: [0 deg]
      T: [ISA]
      A: [0 ft]
