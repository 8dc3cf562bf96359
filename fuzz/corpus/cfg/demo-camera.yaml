# A camera fixed on the helicopter, for
#   jettison render results --series full-tank --state 40 --camera camera.yaml
#       [--times 0,0.25,0.5,0.75,1.0] [--background frame.png]
# Keys, the projection and matching a flight-test photograph: docs/render.md; the camera's
# axes: docs/frames.md, "Camera". A pod under the nose, inboard of and ahead of the tank,
# filming aft and outboard at the pylon and the space below it.
position: [4.2 m, 1.2 m, 0.9 m]     # helicopter axes from the c.g.: x forward, y right, z down
look_at: [0.3 m, 1.45 m, 1.9 m]     # below the mount: where the tank falls
roll: 0 deg                         # about the line of sight; 0: the image's top is up
fov: 80 deg                         # horizontal
width: 1280                         # the image the lens was calibrated at, pixels
height: 720
# distortion: {k1: -0.12, k2: 0.02} # radial, on normalised coordinates (OpenCV's k1, k2)
