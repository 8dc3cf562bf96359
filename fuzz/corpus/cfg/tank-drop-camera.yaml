# A flight-test camera for this case's helicopter (tools/make_example_meshes.py), for
#   jettison run case.yaml && jettison render results --series full-tank --state 0 \
#       --camera camera.yaml --times 0,0.25,0.5,0.75,1.0 [--background frame.png]
# Keys, conventions and the projection: docs/render.md; the axes: docs/frames.md, "Camera".
# A pod under the nose, left of and ahead of the tank, filming aft and outboard at the pylon
# and the space below it, as a camera fixed to the airframe films a jettison.
position: [4.4 m, 0.7 m, 1.05 m]    # helicopter axes from the c.g.: x forward, y right, z down
look_at: [0.3 m, 1.6 m, 2.2 m]      # below and aft of the mount (0.5, 1.6, 1.2): the fall
roll: 0 deg                         # about the line of sight; 0: the image's top is "up"
# or instead of look_at: attitude: [roll, pitch, yaw] of the line of sight, 3-2-1 from the
# helicopter's axes (all 0: looking forward, image upright)
fov: 80 deg                         # horizontal; or focal_length: 4.3 mm, sensor_width: 7.2 mm
width: 1280                         # the image the lens was calibrated at, pixels; a background
height: 720                         # photograph of the same aspect ratio may have another size
# principal_offset: [0, 0]          # principal point from the image centre, px (right, down)
# distortion: {k1: -0.12, k2: 0.02} # radial, on normalised coordinates (OpenCV's k1, k2)
near: 0.05 m                        # nearer than this along the line of sight is not drawn
