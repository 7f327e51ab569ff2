#pragma once

#include <Eigen/Core>

#include "payloads/payload.h"

namespace deltabench::physics {

/// Drag formulas used by the physics (model.md §1). All velocities are air-relative
/// (body velocity minus wind) in the world frame; forces [N] in the world frame.

/// Rotor drag of one rotor: -(omega_i / omega_hover) (m / 4) R diag(D) R^T v_air, so that
/// four rotors at hover speed in a uniform flow give -m R diag(D) R^T v_air.
/// `mass` [kg] is the total vehicle mass, `drag` D [1/s] in B, `R_WB` the base attitude.
Eigen::Vector3d RotorDrag(const Eigen::Vector3d& v_air_W, const Eigen::Matrix3d& R_WB,
                          const Eigen::Vector3d& drag, double mass, double omega,
                          double omega_hover);

/// Quadratic drag -c |v| v [N] with c in N/(m/s)^2.
Eigen::Vector3d QuadraticDrag(const Eigen::Vector3d& v_air_W, double c);

/// Cylinder (link) in cross-flow: -1/2 rho C_d d L |v_n| v_n with v_n the part of v_air
/// normal to the unit axis `axis_W`; `diameter` d and `length` L in m.
Eigen::Vector3d CylinderCrossflowDrag(const Eigen::Vector3d& v_air_W, const Eigen::Vector3d& axis_W,
                                      double diameter, double length, double rho, double cd);

/// Projected area [m^2] of a thin disc (radius, thickness) with unit normal n along the
/// unit direction u: pi r^2 |n.u| + 2 r t sqrt(1 - (n.u)^2).
double DiscProjectedArea(double radius, double thickness, const Eigen::Vector3d& n_W,
                         const Eigen::Vector3d& u_W);

/// Projected area [m^2] of a payload shape along unit direction u given in the payload's
/// own axes (sphere and "given": pi r^2; box: sum of |u_k| times the face areas;
/// cylinder along z: pi r^2 |u_z| + 2 r h sqrt(1 - u_z^2)).
double PayloadProjectedArea(const payloads::PayloadSpec& spec, const Eigen::Vector3d& u_local);

/// Bluff-body drag -1/2 rho C_d A |v| v with a given projected area A [m^2].
Eigen::Vector3d BluffDrag(const Eigen::Vector3d& v_air_W, double area, double rho, double cd);

}  // namespace deltabench::physics
