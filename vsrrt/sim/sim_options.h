#pragma once
// Parameters of the MuJoCo simulation (plain struct with documented defaults).

#include <string>

namespace vsrrt {

/// Options of a Simulator. The defaults give a stiff, critically damped joint servo that tracks a
/// constant command to well under 1 mrad, and sensor renders without shadows or multisampling.
struct SimOptions {
  double timestep = 0.002;  ///< Physics time step [s] (semi-implicit Euler).

  // Joint servo: per joint a MuJoCo position actuator kp = M_ii * w^2 and joint damping
  // 2 * zeta * w * M_ii, with M_ii the joint-space inertia (plus armature) at the initial
  // configuration; gravity and Coriolis forces are cancelled exactly every step (qfrc_applied =
  // qfrc_bias), so the servo settles to the command with no steady-state error.
  double servo_natural_frequency = 60.0;  ///< w [rad/s].
  double servo_damping_ratio = 1.0;       ///< zeta [-].
  double joint_armature = 0.02;           ///< Rotor inertia added to every movable joint [kg m^2].
  bool gravity_compensation = true;       ///< Cancel qfrc_bias every step (see above).

  // SettleAt stops when every joint is within these of its command and at rest.
  double settle_position_tolerance = 1e-4;  ///< [rad]
  double settle_velocity_tolerance = 1e-3;  ///< [rad/s]

  // Generated textures.
  int object_texture_size = 256;  ///< Side of each of the 6 faces of an object's cube texture [texel].
  int table_texture_size = 1024;  ///< Longer side of the table-top texture [texel].

  // Rendering.
  int min_offscreen_width = 1920;   ///< Offscreen buffer at least this wide [px] (grown for cameras).
  int min_offscreen_height = 1440;  ///< Offscreen buffer at least this high [px].
  int overview_supersampling = 2;   ///< Overview rendered this many times larger, then averaged, when it fits.
  std::string gl_backend;           ///< "egl", "osmesa" or "auto"; empty: $VSRRT_GL, else auto (EGL, then OSMesa).
};

}  // namespace vsrrt
