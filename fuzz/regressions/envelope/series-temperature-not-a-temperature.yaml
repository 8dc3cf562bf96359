envelope:
  series:
    - name: bad-temperature
      V: [40 kt]
      T: [ISA+hot]
