// The structure concept: what every model of a clamped flexible structure provides, so that the
// experiment, its initial conditions, the marker path, simulation, statics, linearised modes and the
// fit are written once for all of them. Models: CantileverModel (the planar ANCF beam with a tip
// body, cantilever_model.h) and PlateModel (the ANCF plate with a tip body, plate_model.h).
//
// A model M is constant (geometry, material, mesh, mass matrix, gravity forces); the evolving state
// is State<T> (q, v, t), MuJoCo's split. M provides:
//
//   static constexpr int kDim;          world coordinates the marker moves in: 2 (x, y) or 3 (x, y, z)
//   static constexpr const char* kName; "beam", "plate"
//   using Spec;                         the description M is built from, with
//                                         void validate() const                  (throws ModelError)
//                                         double reference_youngs_modulus_pa() const
//                                         void set_youngs_modulus_pa(double)     (other moduli scale with it)
//                                         RayleighDamping damping
//                                         std::optional<...> tip_body            (with a mass_kg)
//   using Matrix, Solver;               the iteration matrix and its factorisation:
//                                         bool Solver::factorize(const Matrix&), solve_in_place(VectorXd&/MatrixXd&)
//   using Load;                         a constant load of a static solve
//   static SimulationSettings default_simulation();   solver settings the structure needs
//
//   explicit M(const Spec&);  const Spec& spec() const;
//   int num_dofs() const;
//   const Eigen::VectorXd& coordinate_scale() const;  weights of the unit-aware Newton norm
//   Eigen::VectorXd reference_configuration() const;  undeformed and unstrained (straight, flat)
//   Parameters<double> nominal_parameters() const;    E factor 1, the spec's damping, tip mass factor 1
//   template <T> void residual(q, v, a, p, load_factor, load, &r) const;   equations of motion, r = 0
//   template <T> void residual(q, v, a, p, &r) const;                       free motion (factor 1, no load)
//   void iteration_matrix(q, c_m, c_d, c_k, p, load_factor, &S) const;      Newton's matrix
//   Matrix make_matrix() const;
//   std::string check_state(q) const;                 empty, or why q is not a state the model describes
//   template <T> Eigen::Matrix<T, kDim, 1> marker_position(q) const, marker_velocity(q, v) const;   [m], [m/s]
//   Load tip_load(const Eigen::Matrix<double, kDim, 1>& force_n) const;     a force on the tip [N]
//   Eigen::MatrixXd tip_force_directions() const;     num_dofs x kDim: generalized forces of a unit tip force
//                                                     (its transpose maps v to the tip's velocity)
//   Frame tip_frame(q) const, marker_frame(q) const;  world frames (frame.h) at the tip and the marker
//
// The tip is where the tip body is attached (the beam's free end; a point of the plate's free edge),
// or the marker's attachment when there is no tip body. Everything templated on T is compiled for
// the scalars of scalar_types.h.
#pragma once

#include "flexid/ancf/frame.h"
#include "flexid/ancf/parameters.h"
#include "flexid/ancf/simulation_settings.h"
