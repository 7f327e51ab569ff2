#!/usr/bin/env python3
"""The example PD plug-in (examples/controller_plugin/pd_controller.c) written in Python, and
both flown on the same episode.

The law, at each update (the outer-loop rate, 100 Hz by default), as in the C file:
  a   = a_d + kp (p_d - p) + kd (v_d - v) + ki * integral(p_d - p)   [m/s^2, world]
  F   = mass (a + g z_W), tilted at most tilt_max from the vertical   [N]
  T   = F . z_B (the current body z), clamped to [0, thrust_max]
  R_d = body z along F, heading yaw_d
  w   = -K e_R + R^T (0, 0, yaw_rate_d),  e_R = vee(R_d^T R - R^T R_d) / 2
  servo velocity = arm_kp (q_0 - q), clamped to arm_velocity_limit
The bench's shared rate loop and mixer track w below it, as for every controller. It is
written with plain floats in the C file's order of operations, so the two agree to
round-off (here: bit for bit, see below).

usage (from the repository root, after `make build`):
  PYTHONPATH=build/release/python python3 examples/python/pd_controller.py \\
      [--plugin build/release/examples/controller_plugin/libpd_controller.so] \\
      [--config configs/hover_arm_payload.ini] [--duration 10] [--seed 1]
prints both episodes' figures and the largest difference between their telemetry.
"""

import argparse
import math
import sys

import deltabench

DEFAULTS = {
    "mass": (1.382, 0.01, 100.0),  # kg: configs/vehicle.ini, 1.279 base + 0.103 arm, no payload
    "gravity": (9.81, 0.1, 100.0),
    "kp": (6.25, 0.0, 100.0),      # 1/s^2: natural frequency 2.5 rad/s
    "kd": (4.0, 0.0, 100.0),       # 1/s: damping 0.8
    "ki": (0.0, 0.0, 100.0),       # 1/s^3: off (a pure PD)
    "integral_limit": (3.0, 0.0, 100.0),
    "attitude_p": (6.0, 0.0, 100.0),
    "yaw_p": (2.8, 0.0, 100.0),
    "rate_max": (3.0, 0.01, 100.0),
    "tilt_max": (0.6, 0.01, 1.5),
    "thrust_max": (25.0, 0.01, 1000.0),
    "arm_kp": (5.0, 0.0, 100.0),
    "arm_velocity_limit": (3.0, 0.01, 100.0),
}


def clamp(v, lo, hi):
    return lo if v < lo else (hi if v > hi else v)


def rotation(q):
    """R (rows) of a unit quaternion (w, x, y, z): body -> world."""
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    w, x, y, z = q[0] / n, q[1] / n, q[2] / n, q[3] / n
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
            (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
            (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


class PDController:
    """PD on the base position, thrust and attitude from the desired force, the arm held at
    its first measured joint angles. Keys as the plug-in's (PDController(kp=4.0, ...))."""

    name = "python_pd"

    def __init__(self, **config):
        c = {}
        for key, value in config.items():
            if key not in DEFAULTS:
                raise ValueError(f"unknown key '{key}' (expected {', '.join(DEFAULTS)})")
            _, lo, hi = DEFAULTS[key]
            if not (isinstance(value, (int, float)) and math.isfinite(value) and lo <= value <= hi):
                raise ValueError(f"key '{key}' value '{value}': expected a number in [{lo}, {hi}]")
            c[key] = float(value)
        for key, (default, _, _) in DEFAULTS.items():
            setattr(self, key, c.get(key, default))
        self.reset()

    def reset(self):
        self.started = False
        self.t_prev = 0.0
        self.integral = [0.0, 0.0, 0.0]
        self.q_hold = None

    def update(self, o, r):
        dt = clamp(o.t - self.t_prev, 0.0, 0.1) if self.started else 0.0
        self.started = True
        self.t_prev = o.t
        # the flight computer's state estimate once it has started, the mocap sample before
        est = o.estimate
        src = est if est.valid else o
        p, v, q = src.p_WB.tolist(), src.v_WB.tolist(), src.q_WB.tolist()
        p_d, v_d, a_d = r.p_WB.tolist(), r.v_WB.tolist(), r.a_WB.tolist()
        m, g = self.mass, self.gravity

        # position PID -> desired acceleration -> desired force (world)
        F = [0.0, 0.0, 0.0]
        for i in range(3):
            e_p = p_d[i] - p[i]
            self.integral[i] = clamp(self.integral[i] + self.ki * e_p * dt, -self.integral_limit,
                                     self.integral_limit)
            a = a_d[i] + self.kp * e_p + self.kd * (v_d[i] - v[i]) + self.integral[i]
            F[i] = m * a
        F[2] += m * g
        if F[2] < 0.1 * m * g:
            F[2] = 0.1 * m * g
        f_xy = math.sqrt(F[0] * F[0] + F[1] * F[1])
        f_xy_max = math.tan(self.tilt_max) * F[2]
        if f_xy > f_xy_max:
            F[0] *= f_xy_max / f_xy
            F[1] *= f_xy_max / f_xy

        # thrust: the desired force along the current body z
        R = rotation(q)
        thrust = clamp(F[0] * R[0][2] + F[1] * R[1][2] + F[2] * R[2][2], 0.0, self.thrust_max)

        # desired attitude: z along F, heading yaw_d
        fn = norm(F)
        zd = (F[0] / fn, F[1] / fn, F[2] / fn)
        yd = cross(zd, (math.cos(r.yaw), math.sin(r.yaw), 0.0))
        fn = norm(yd)
        yd = (yd[0] / fn, yd[1] / fn, yd[2] / fn)
        xd = cross(yd, zd)
        Rd = ((xd[0], yd[0], zd[0]), (xd[1], yd[1], zd[1]), (xd[2], yd[2], zd[2]))

        # e_R = vee(Rd^T R - R^T Rd) / 2, in the body frame
        def M(i, j):
            s = 0.0
            for k in range(3):
                s += Rd[k][i] * R[k][j] - R[k][i] * Rd[k][j]
            return 0.5 * s

        e = (M(2, 1), M(0, 2), M(1, 0))
        yr = r.yaw_rate
        rmax = self.rate_max
        rates = (clamp(-self.attitude_p * e[0] + R[2][0] * yr, -rmax, rmax),
                 clamp(-self.attitude_p * e[1] + R[2][1] * yr, -rmax, rmax),
                 clamp(-self.yaw_p * e[2] + R[2][2] * yr, -rmax, rmax))

        # the arm: hold the joint angles of the first encoder sample
        servo_q = o.servo_q.tolist()
        if self.q_hold is None and o.servo_stamp >= 0.0:
            self.q_hold = servo_q
        lim = self.arm_velocity_limit
        servo = ((0.0, 0.0, 0.0) if self.q_hold is None else
                 tuple(clamp(self.arm_kp * (self.q_hold[i] - servo_q[i]), -lim, lim)
                       for i in range(3)))
        return deltabench.Command(thrust, rates, None, servo)

    def trim(self, t):
        """A trimmed start (optional, as the plug-in's dbc_trim): the integrator holds the
        trim's steady force (the acceleration the trim thrust gives beyond what the PD terms
        ask for at the trim; none with ki = 0), the arm holds the trim's joint angles."""
        R = rotation(t.q_WB.tolist())
        r = t.reference
        a_wb, v_wb, v_ref = r.a_WB.tolist(), t.v_WB.tolist(), r.v_WB.tolist()
        for i in range(3):
            a_trim = t.thrust * R[i][2] / self.mass - (self.gravity if i == 2 else 0.0)
            a_pd = a_wb[i] + self.kd * (v_ref[i] - v_wb[i])
            self.integral[i] = (clamp(a_trim - a_pd, -self.integral_limit, self.integral_limit)
                                if self.ki > 0.0 else 0.0)
        self.q_hold = t.servo_q.tolist()
        return True


def compare(config, plugin, duration, seed):
    """Flies the episode with the C plug-in and with PDController; returns both results and
    the largest absolute difference over the telemetry's numeric columns."""
    scenario = deltabench.Scenario(config, set={"controller.plugin": plugin,
                                                "episode.duration": duration})
    c_result = deltabench.run(scenario, seed=seed, controller="plugin")
    py_result = deltabench.run(scenario, seed=seed, controller=PDController())
    largest = 0.0
    for column, values in c_result.telemetry.items():
        if values.dtype.kind == "f":
            diff = abs(values - py_result.telemetry[column])
            largest = max(largest, float(diff.max()) if len(diff) else 0.0)
    return c_result, py_result, largest


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--plugin", default="build/release/examples/controller_plugin/libpd_controller.so")
    ap.add_argument("--config", default="configs/hover_arm_payload.ini")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    c_result, py_result, largest = compare(args.config, args.plugin, args.duration, args.seed)
    print(f"{args.config}, seed {args.seed}, {args.duration:g} s")
    print(f"{'':24}{'C plug-in':>14}{'Python':>14}")
    print(f"{'controller':24}{c_result.controller:>14}{py_result.controller:>14}")
    print(f"{'status':24}{c_result.status:>14}{py_result.status:>14}")
    for metric in ("base_rmse", "base_max_error", "ee_rmse", "max_tilt"):
        a, b = (("-" if v is None else f"{v:.9g}")  # None: no tick after settle_time
                for v in (c_result.metrics[metric], py_result.metrics[metric]))
        print(f"{metric:24}{a:>14}{b:>14}")
    print(f"{'wall time [s]':24}{c_result.wall_s:14.3f}{py_result.wall_s:14.3f}")
    print(f"largest telemetry difference: {largest:.3g}")
    return 0 if c_result.status == py_result.status else 1


if __name__ == "__main__":
    sys.exit(main())
