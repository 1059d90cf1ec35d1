# One perspective camera 1.0 m from the plate's tip region, 35 degrees to the side of the plate's
# z axis and 12 degrees above it, looking at (0.20, -0.20, 0.04) m: the tip's x motion changes its
# distance to the camera, so the planar map of a plane would not describe what it sees. No lens
# distortion. (interface.md's cameras: form; X_c = R X_w + t.)
cameras:
  - name: plate_camera
    image_size_px: [640, 480]
    camera_matrix: [[1250.0, 0.0, 320.0], [0.0, 1250.0, 240.0], [0.0, 0.0, 1.0]]
    dist_coeffs: [0.0, 0.0, 0.0, 0.0, 0.0]
    rotation: [[0.819152044289, 0.000000000000, -0.573576436351], [0.119253246695, -0.978147600734, 0.170311286565], [-0.561042415054, -0.207911690818, -0.801251606757]]
    translation_m: [-0.140887351404, -0.226292620948, 1.102676209118]
