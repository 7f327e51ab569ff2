/*
 * deltabench controller plug-in ABI (plain C; compiles as C99 and as C++).
 *
 * A plug-in is a shared library (.so) that exports the functions declared below with C
 * linkage. The bench loads it with dlopen (`--controller-plugin PATH`), checks
 * dbc_abi_version() against DELTABENCH_CONTROLLER_ABI_VERSION, creates one instance per
 * episode with the scenario's key/value configuration, calls dbc_update at the outer-loop
 * rate (controller.outer_loop_rate, 100 Hz by default) and destroys the instance at the end
 * of the episode. Below the plug-in the bench runs the shared inner loop of every
 * controller: a PX4-style body-rate PID and the mixer, at rate_loop.rate (500 Hz) on the
 * latest gyro sample; the plug-in's thrust, body rates and torque feed-forward are held
 * between two dbc_update calls.
 *
 * Conventions (as the bench, see docs/controllers.md): SI units; world frame W = ENU (x east,
 * y north, z up, gravity -9.81 m/s^2 along z); body frame B = FLU (x forward, y left, z up);
 * arm frame A = origin at the arm base (0.04 m below the body origin by default), axes
 * parallel to B. Quaternions are (w, x, y, z), unit, and rotate B vectors into W. Vectors
 * are (x, y, z).
 *
 * Rules for a plug-in:
 *  - No C++ exception may leave any of these functions (catch everything and report it
 *    through the error buffer); an exception crossing a C ABI is undefined behaviour.
 *  - The error buffers are owned by the bench: write at most error_size bytes including
 *    the terminating NUL (snprintf(error, error_size, ...)).
 *  - The config strings are valid only during dbc_create: copy what you keep.
 *  - Determinism: the same configuration and the same sequence of inputs must give the
 *    same outputs (no clock, no global random generator); dbc_reset must restore the state
 *    right after dbc_create exactly. The bench may run many instances of one plug-in in one
 *    process (one after the other), so keep no mutable global state.
 *  - A non-finite command ends the episode with status non_finite; a non-zero return of
 *    dbc_update ends it with status controller_error and the message.
 *
 * Version history: 1 = the sensors only; 2 = dbc_observation ends with the flight
 * computer's state estimate (dbc_estimate). A version-1 plug-in keeps working unchanged: the
 * bench accepts both, and version 2 only appends fields, so a version-1 plug-in reads the
 * same first fields it always did (and never sees the estimate).
 */
#ifndef DELTABENCH_CONTROL_PLUGIN_ABI_H_
#define DELTABENCH_CONTROL_PLUGIN_ABI_H_

#include <stddef.h>
#include <stdint.h>

#define DELTABENCH_CONTROLLER_ABI_VERSION 2

#if defined(__GNUC__) || defined(__clang__)
#define DBC_EXPORT __attribute__((visibility("default")))
#else
#define DBC_EXPORT
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* The flight computer's state estimate of the base (estimator.type = ekf | complementary |
 * raw; docs/controllers.md): the IMU propagated and the delayed motion capture fused at its
 * stamp, predicted to the newest IMU sample. What the built-in controllers fly on. */
typedef struct dbc_estimate {
  double stamp;        /* s, time the estimate holds for; -1 before anything arrived */
  double valid;        /* 1 once the first pose arrived, 0 before (then p, v, q are not estimated) */
  double p_WB[3];      /* m, base position, W */
  double v_WB[3];      /* m/s, base velocity, W */
  double q_WB[4];      /* -, (w, x, y, z), body -> world */
  double omega_B[3];   /* rad/s, body rates with the gyro bias estimate removed, B */
  double accel_bias_B[3]; /* m/s^2, estimated accelerometer bias, B */
  double gyro_bias_B[3];  /* rad/s, estimated gyro bias, B */
  /* variances: position [m^2, W], velocity [(m/s)^2, W], attitude error [rad^2, B], gyro
   * bias [(rad/s)^2], accelerometer bias [(m/s^2)^2], 3 each in that order (0 for raw) */
  double covariance_diag[15];
} dbc_estimate;

/* What the controller may know: sensor outputs and the state estimate (never the
 * simulator's truth). Each sensor's *_stamp is the time [s] of its last sample (-1 before
 * the first); values hold their last sample between samples. */
typedef struct dbc_observation {
  double t; /* s, controller time of this call */

  /* motion capture: pose (with latency) and the mocap system's differentiated velocity */
  double mocap_stamp; /* s */
  double p_WB[3];     /* m, body origin in W */
  double q_WB[4];     /* -, (w, x, y, z), body -> world */
  double v_WB[3];     /* m/s, in W */

  /* IMU, body frame */
  double imu_stamp;           /* s */
  double specific_force_B[3]; /* m/s^2, accelerometer: a - g in B (about +9.81 z at rest) */
  double omega_B[3];          /* rad/s, gyro */

  /* delta-arm servo encoders (quantised) */
  double servo_stamp;    /* s */
  double servo_q[3];     /* rad, joint angles of servos 0, 1, 2 */
  double servo_q_dot[3]; /* rad/s */

  /* the flight computer's own last motor commands (rotor i at azimuth 45 + 90 i deg) */
  double motor_command[4]; /* rad/s */

  /* version 2: the state estimate (a version-1 plug-in's struct ends before it) */
  dbc_estimate estimate;
} dbc_observation;

/* References from the planner for the base (world) and the end-effector. */
typedef struct dbc_reference {
  double p_WB[3]; /* m, desired body origin, W */
  double v_WB[3]; /* m/s */
  double a_WB[3]; /* m/s^2 */
  double j_WB[3]; /* m/s^3 */
  double yaw;      /* rad, heading of x_B from x_W about z_W */
  double yaw_rate; /* rad/s */

  double effector_frame; /* 0: p_E, v_E, a_E in the arm frame A; 1: in the world W */
  double p_E[3];         /* m, desired end-effector (platform centre) position */
  double v_E[3];         /* m/s */
  double a_E[3];         /* m/s^2 */
} dbc_reference;

/* What the controller returns for the shared rate loop and the servos. The bench zeroes
 * the struct before each dbc_update. */
typedef struct dbc_command {
  double thrust;            /* N, collective thrust along +z_B */
  double body_rates[3];     /* rad/s, desired body rates, B */
  double torque_ff[3];      /* N m, body-torque feed-forward added in the rate loop, B */
  double servo_velocity[3]; /* rad/s, velocity commands of servos 0, 1, 2 */
} dbc_command;

/* One configuration entry: the scenario's plug-in keys, as text. */
typedef struct dbc_kv {
  const char* key;
  const char* value;
} dbc_kv;

/* Required. Must return DELTABENCH_CONTROLLER_ABI_VERSION of the header it was built with
 * (the bench takes 1 and 2). */
DBC_EXPORT uint32_t dbc_abi_version(void);

/* Required. Creates one controller from n key/value pairs. Returns an opaque handle, or NULL
 * with a message in error (for a bad key or value: name the key, the value and what is
 * expected). */
DBC_EXPORT void* dbc_create(const dbc_kv* config, size_t n, char* error, size_t error_size);

/* Required. Back to the state right after dbc_create. */
DBC_EXPORT void dbc_reset(void* controller);

/* Required. One control step. Returns 0 on success; non-zero = failure, with a message in
 * error (the episode ends with status controller_error). */
DBC_EXPORT int dbc_update(void* controller, const dbc_observation* observation,
                          const dbc_reference* reference, dbc_command* command, char* error,
                          size_t error_size);

/* Required. Frees the controller (NULL is allowed and ignored). */
DBC_EXPORT void dbc_destroy(void* controller);

/* Optional. A short name for outputs ("my_pid"); the bench uses the file name otherwise. */
DBC_EXPORT const char* dbc_name(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* DELTABENCH_CONTROL_PLUGIN_ABI_H_ */
