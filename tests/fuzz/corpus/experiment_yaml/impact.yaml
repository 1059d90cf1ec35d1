description: "The impact sample as a user describes it (E a handbook guess, damping unknown): the 1 mm x 400 mm wire with a 1 g target at rest in its sag, the tip struck downwards at 0.4 m/s: two modes"
beam:
  length_m: 0.400
  cross_section: {shape: circle, diameter_m: 0.001}
  density_kg_m3: 7850
  youngs_modulus_pa: 1.9e11
  elements: 8
tip_body:
  mass_kg: 0.001
marker_offset_m: [0.0, 0.0]
gravity_m_s2: 9.81
damping: {alpha_per_s: 0.0, beta_s: 0.0}
initial: {shape: tip_velocity, tip_velocity_m_s: [0.0, -0.4]}
simulation: {duration_s: 4.0, step_s: 1.0e-3, spectral_radius: 0.5}
