description: "TRUE parameters of the stereo plate sample (what synth rendered): the paper's 400 x 204 x 0.4 mm steel plate with 400 g at the centre of its free edge, released from its sag under an extra tip force, the target on the free edge's corner nearest the cameras (filmed by two)"
plate:
  length_m: 0.400
  width_m: 0.204
  thickness_m: 0.0004
  density_kg_m3: 7850
  youngs_modulus_pa: 2.0e11
  poisson_ratio: 0.3
  mesh: [4, 2]            # elements along the length, across the width
  clamped_edge: x_min
tip_body:
  mass_kg: 0.400
  attachment_m: 0.0       # across the free edge from its centre (world z)
  com_offset_m: [0.0, 0.0, 0.0]
  inertia_kg_m2: [0.0, 0.0, 0.0]
marker_attachment_m: 0.102   # the corner of the free edge nearest the camera
marker_offset_m: [0.0, 0.0, 0.0]   # tip frame (t, n, w)
gravity_m_s2: 9.81
damping: {alpha_per_s: 0.05, beta_s: 0.0}
initial: {shape: static_tip_force, tip_force_n: [0.0, -0.5, 0.05]}
simulation: {duration_s: 5.0, step_s: 1.0e-3}
