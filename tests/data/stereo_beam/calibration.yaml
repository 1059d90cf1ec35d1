# A stereo pair (scripts/plate_stereo_cameras.py): 0.8 m from (0.25, -0.03, 0) m,
# camera 1 25 degrees to -x of the world z axis, camera 2 15 degrees to +x, both 12 degrees above;
# each with its own focal length and radial distortion. interface.md's cameras: form, X_c = R X_w + t.
cameras:
  - name: left
    image_size_px: [640, 480]
    camera_matrix: [[1250.0, 0.0, 320.0], [0.0, 1250.0, 240.0], [0.0, 0.0, 1.0]]
    dist_coeffs: [-0.04, 0.02, 0.0, 0.0, 0.0]
    rotation: [[0.906307787037, 0.000000000000, 0.422618261741], [-0.087867277369, -0.978147600734, 0.188431984404], [0.413383038748, -0.207911690818, -0.886502787416]]
    translation_m: [-0.226576946759, -0.007377608680, 0.690416889588]
  - name: right
    image_size_px: [640, 480]
    camera_matrix: [[1300.0, 0.0, 320.0], [0.0, 1300.0, 240.0], [0.0, 0.0, 1.0]]
    dist_coeffs: [0.03, -0.01, 0.0, 0.0, 0.0]
    rotation: [[0.965925826289, 0.000000000000, -0.258819045103], [0.053811505283, -0.978147600734, 0.200827271748], [-0.253163227991, -0.207911690818, -0.944818029471]]
    translation_m: [-0.241481456572, -0.042797304343, 0.857053456273]
# baseline 0.5353 m
