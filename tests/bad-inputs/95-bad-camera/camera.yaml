# a camera under the fuselage's nose looking at the store (docs/render.md)
position: [4 m, 0.7 m, 1.05 m]
fov: 80 dgr
look_at: [0 m, 1.3 m, 1.5 m]
width: 640
height: 360
