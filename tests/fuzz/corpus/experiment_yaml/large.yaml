description: "The large release as a user describes it: E a handbook guess, damping unknown"
beam:
  length_m: 0.400
  cross_section: {shape: circle, diameter_m: 0.001}
  density_kg_m3: 7850
  youngs_modulus_pa: 1.9e11
  elements: 8
tip_body:
  mass_kg: 0.020
  com_offset_m: [0.0, 0.0]
  inertia_kg_m2: 0.0
marker_offset_m: [0.0, 0.0]
gravity_m_s2: 9.81
damping: {alpha_per_s: 0.0, beta_s: 0.0}
initial: {shape: straight}
simulation: {duration_s: 10.0, step_s: 1.0e-3, spectral_radius: 0.5}
