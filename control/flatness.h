#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace deltabench::control {

/// Parameters of the flatness map.
struct FlatnessConfig {
  double mass{1.382};                         ///< kg, believed total mass (thrust in N)
  Eigen::Vector3d rotor_drag{0.5, 0.4, 0.0};  ///< 1/s, mass-normalised D = diag(d_x, d_y, d_z), B
  double gravity{9.81};                       ///< m/s^2, along -z_W
  /// m/s^2, below this |y_C x alpha| (or |beta x x_B|) the thrust direction is undefined
  /// (free fall, or thrust along y_C) and the fallback is used
  double degenerate_threshold{1e-6};
};

/// Throws std::invalid_argument naming `<key>.<field>` unless mass > 0, gravity >= 0,
/// the drag coefficients >= 0 and the threshold > 0 (all finite).
void ValidateFlatnessConfig(const FlatnessConfig& config, const std::string& key = "flatness");

/// Flat outputs and their derivatives (world W, ENU).
struct FlatnessInput {
  Eigen::Vector3d acceleration{Eigen::Vector3d::Zero()};  ///< m/s^2, a
  Eigen::Vector3d jerk{Eigen::Vector3d::Zero()};          ///< m/s^3, j = da/dt
  Eigen::Vector3d velocity{Eigen::Vector3d::Zero()};      ///< m/s, v (the drag acts on it)
  double yaw{0.0};                                        ///< rad, psi
  double yaw_rate{0.0};                                   ///< rad/s, psi_dot
  /// m/s^2, the rate of the velocity the drag acts on, for the drag's rate of change D v_dot
  /// in the body rates and c_dot; unset: `acceleration` (a consistent flat trajectory). A
  /// controller whose `acceleration` carries a disturbance compensation sets it to the
  /// acceleration the vehicle actually follows (the reference's): at a steady disturbance
  /// the commanded a is not v_dot, and D a would command a spurious constant rate.
  std::optional<Eigen::Vector3d> velocity_rate;
};

/// Thrust, attitude and body rates that realise a FlatnessInput.
struct FlatnessOutput {
  Eigen::Matrix3d R_WB{Eigen::Matrix3d::Identity()};    ///< columns x_B, y_B, z_B (world)
  double collective{0.0};                               ///< m/s^2, mass-normalised thrust c = T / m
  double thrust{0.0};                                   ///< N, T = m c along +z_B
  double collective_rate{0.0};                          ///< m/s^3, dc/dt
  Eigen::Vector3d body_rates{Eigen::Vector3d::Zero()};  ///< rad/s, omega (frame B)
  bool degenerate{false};                               ///< the fallback was used (see FlatnessMap)
};

/// The differential-flatness map of a quadrotor with linear rotor drag (after Faessler,
/// Franchi, Scaramuzza, RA-L 2018). Model (mass-normalised, world):
///
///   v_dot = c z_B - g z_W - R D R^T v,   R_dot = R [omega]x,   D = diag(d_x, d_y, d_z).
///
/// Attitude. Writing R D R^T v = sum_i d_i (e_i^T v) e_i over the body axes and projecting
/// the model on x_B, y_B, z_B gives, with alpha = a + g z_W + d_x v,
/// beta = a + g z_W + d_y v, gamma = a + g z_W + d_z v:
///   x_B^T alpha = 0,  y_B^T beta = 0,  c = z_B^T gamma.
/// With the heading x_C = (cos psi, sin psi, 0), y_C = (-sin psi, cos psi, 0) and the yaw
/// constraint x_B^T y_C = 0 (ZYX yaw = psi):
///   x_B = (y_C x alpha) / |y_C x alpha|,  y_B = (beta x x_B) / |beta x x_B|,  z_B = x_B x y_B.
/// (With d_x = d_y this is model.md §5: z_B = alpha / |alpha|, x_B = y_C x z_B normalised.)
///
/// Body rates. Differentiating the three constraints with x_B_dot = w_z y_B - w_y z_B,
/// y_B_dot = -w_z x_B + w_x z_B and y_C_dot = -psi_dot x_C gives the linear system
///   (1) -(z_B^T alpha) w_y + (y_B^T alpha) w_z = -x_B^T (j + d_x a)
///   (2)  (z_B^T beta)  w_x - (x_B^T beta)  w_z = -y_B^T (j + d_y a)
///   (3) -(z_B^T y_C)   w_y + (y_B^T y_C)   w_z =  psi_dot x_B^T x_C
/// solved as (1, 3) for (w_y, w_z), then (2) for w_x; and
///   c_dot = z_B^T (j + d_z a) + w_y x_B^T gamma - w_x y_B^T gamma.
/// With D = 0: w_x = -y_B^T j / c, w_y = x_B^T j / c. Here a and j are taken as the time
/// derivatives of v and a: the rates are exact for a consistent reference.
///
/// Fallback (free fall a + g z_W -> 0, or a thrust direction along y_C): when
/// |y_C x alpha| or |beta x x_B| is below degenerate_threshold, z_B is kept from the last
/// regular call (z_W on a fresh map), x_B = y_C x z_B normalised (the last R if that too is
/// degenerate), c = z_B^T gamma (about 0 in free fall), w_x = w_y = 0 and w_z from (3) (or
/// psi_dot); `degenerate` is set. The same rates fallback applies when the (1, 3) system or
/// (2) is singular (|det| or |z_B^T beta| below the threshold; with D = 0,
/// det = -c y_B^T y_C, zero at a pitch of 90 deg). Outputs are always finite for finite
/// input. A downward demand (a_z < -g) gives an inverted attitude with c > 0: limiting the
/// tilt is the caller's job.
class FlatnessMap {
 public:
  /// Throws std::invalid_argument as ValidateFlatnessConfig.
  explicit FlatnessMap(const FlatnessConfig& config);

  /// Forgets the attitude kept for the fallback.
  void Reset();

  /// The thrust, attitude and rates for one sample of the flat outputs.
  FlatnessOutput Compute(const FlatnessInput& input);

  [[nodiscard]] const FlatnessConfig& config() const { return config_; }

 private:
  FlatnessConfig config_;
  Eigen::Matrix3d last_R_WB_{Eigen::Matrix3d::Identity()};
  bool has_last_{false};
};

}  // namespace deltabench::control
