/*
 * Example deltabench controller plug-in: PD (optionally + I) on the base position, thrust
 * and attitude from the desired force, the delta arm held at its first measured joint
 * angles.
 *
 * It is written against control/plugin_abi.h only and shows everything a plug-in has to
 * do: parse its keys (the scenario's [plugin] section) in dbc_create, keep all state in the
 * instance, restore it in dbc_reset, report failures through the error buffer.
 *
 * The law, at each dbc_update (the outer-loop rate, 100 Hz by default):
 *   a   = a_d + kp (p_d - p) + kd (v_d - v) + ki * integral(p_d - p)   [m/s^2, world]
 *   F   = mass (a + g z_W), tilted at most tilt_max from the vertical   [N]
 *   T   = F . z_B (the current body z), clamped to [0, thrust_max]
 *   R_d = body z along F, heading yaw_d
 *   w   = -K e_R + R^T (0, 0, yaw_rate_d),  e_R = vee(R_d^T R - R^T R_d) / 2
 *   servo velocity = arm_kp (q_0 - q), clamped to arm_velocity_limit
 * The bench's shared rate loop tracks w below the plug-in.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/plugin_abi.h"

typedef struct {
  double mass;        /* kg, believed total mass (vehicle + arm + payload) */
  double gravity;     /* m/s^2 */
  double kp;          /* 1/s^2, position gain */
  double kd;          /* 1/s, velocity gain */
  double ki;          /* 1/s^3, position integral gain */
  double integral_limit; /* m/s^2, per axis */
  double attitude_p;  /* 1/s, roll / pitch attitude gain */
  double yaw_p;       /* 1/s */
  double rate_max;    /* rad/s, body-rate command limit */
  double tilt_max;    /* rad */
  double thrust_max;  /* N */
  double arm_kp;      /* 1/s, joint hold gain */
  double arm_velocity_limit; /* rad/s */
} pd_config;

typedef struct {
  pd_config config;
  /* state, restored by dbc_reset */
  int started;
  double t_prev;
  double integral[3];
  int hold_set;
  double q_hold[3];
} pd_controller;

static const pd_config kDefaults = {
    1.382, /* mass: configs/vehicle.ini, 1.279 base + 0.103 arm, no payload */
    9.81,  /* gravity */
    6.25,  /* kp: natural frequency 2.5 rad/s */
    4.0,   /* kd: damping 0.8 */
    0.0,   /* ki: off (a pure PD); > 0 removes a steady force but winds up in transients */
    3.0,   /* integral_limit */
    6.0,   /* attitude_p */
    2.8,   /* yaw_p */
    3.0,   /* rate_max */
    0.6,   /* tilt_max */
    25.0,  /* thrust_max: 4 k_f omega_max^2 = 27.1 N less a margin */
    5.0,   /* arm_kp */
    3.0,   /* arm_velocity_limit */
};

typedef struct {
  const char* key;
  size_t offset;
  double lo, hi;
  const char* unit;
} pd_key;

#define PD_KEY(name, lo, hi, unit) {#name, offsetof(pd_config, name), lo, hi, unit}
static const pd_key kKeys[] = {
    PD_KEY(mass, 0.01, 100.0, "kg"),
    PD_KEY(gravity, 0.1, 100.0, "m/s^2"),
    PD_KEY(kp, 0.0, 100.0, "1/s^2"),
    PD_KEY(kd, 0.0, 100.0, "1/s"),
    PD_KEY(ki, 0.0, 100.0, "1/s^3"),
    PD_KEY(integral_limit, 0.0, 100.0, "m/s^2"),
    PD_KEY(attitude_p, 0.0, 100.0, "1/s"),
    PD_KEY(yaw_p, 0.0, 100.0, "1/s"),
    PD_KEY(rate_max, 0.01, 100.0, "rad/s"),
    PD_KEY(tilt_max, 0.01, 1.5, "rad"),
    PD_KEY(thrust_max, 0.01, 1000.0, "N"),
    PD_KEY(arm_kp, 0.0, 100.0, "1/s"),
    PD_KEY(arm_velocity_limit, 0.01, 100.0, "rad/s"),
};
#define PD_KEY_COUNT (sizeof kKeys / sizeof kKeys[0])

static double clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

static void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm(const double a[3]) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

/* R (row-major) from a unit quaternion (w, x, y, z): body -> world */
static void rotation(const double q[4], double R[3][3]) {
  const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  R[0][0] = 1 - 2 * (y * y + z * z);
  R[0][1] = 2 * (x * y - w * z);
  R[0][2] = 2 * (x * z + w * y);
  R[1][0] = 2 * (x * y + w * z);
  R[1][1] = 1 - 2 * (x * x + z * z);
  R[1][2] = 2 * (y * z - w * x);
  R[2][0] = 2 * (x * z - w * y);
  R[2][1] = 2 * (y * z + w * x);
  R[2][2] = 1 - 2 * (x * x + y * y);
}

#ifdef PD_CONTROLLER_ABI_V1
/* built as a version-1 plug-in (the test suite's check that those keep working): it reports
 * version 1 and flies on the motion-capture fields, which is all version 1 had */
DBC_EXPORT uint32_t dbc_abi_version(void) { return 1; }
#else
DBC_EXPORT uint32_t dbc_abi_version(void) { return DELTABENCH_CONTROLLER_ABI_VERSION; }
#endif

DBC_EXPORT const char* dbc_name(void) { return "example_pd"; }

DBC_EXPORT void* dbc_create(const dbc_kv* config, size_t n, char* error, size_t error_size) {
  pd_config c = kDefaults;
  size_t i, k;
  for (i = 0; i < n; ++i) {
    const pd_key* key = NULL;
    char* end = NULL;
    double value;
    for (k = 0; k < PD_KEY_COUNT; ++k) {
      if (strcmp(config[i].key, kKeys[k].key) == 0) key = &kKeys[k];
    }
    if (key == NULL) {
      snprintf(error, error_size,
               "unknown key '%s' (expected mass, gravity, kp, kd, ki, integral_limit, "
               "attitude_p, yaw_p, rate_max, tilt_max, thrust_max, arm_kp, "
               "arm_velocity_limit)",
               config[i].key);
      return NULL;
    }
    value = strtod(config[i].value, &end);
    if (end == config[i].value || *end != '\0' || !isfinite(value) || value < key->lo ||
        value > key->hi) {
      snprintf(error, error_size, "key '%s' value '%s': expected a number in [%g, %g] %s",
               key->key, config[i].value, key->lo, key->hi, key->unit);
      return NULL;
    }
    *(double*)((char*)&c + key->offset) = value;
  }
  {
    pd_controller* p = (pd_controller*)calloc(1, sizeof *p);
    if (p == NULL) {
      snprintf(error, error_size, "out of memory");
      return NULL;
    }
    p->config = c;
    return p;
  }
}

DBC_EXPORT void dbc_reset(void* controller) {
  pd_controller* p = (pd_controller*)controller;
  const pd_config c = p->config;
  memset(p, 0, sizeof *p);
  p->config = c;
}

/* the pose the law flies on: the flight computer's state estimate once it has started, the
 * mocap sample before (a version-1 build: the mocap sample, all that version 1 had) */
static void flown_state(const dbc_observation* o, const double** p_WB, const double** v_WB,
                        const double** q_WB) {
#ifdef PD_CONTROLLER_ABI_V1
  *p_WB = o->p_WB;
  *v_WB = o->v_WB;
  *q_WB = o->q_WB;
#else
  *p_WB = o->estimate.valid > 0.0 ? o->estimate.p_WB : o->p_WB;
  *v_WB = o->estimate.valid > 0.0 ? o->estimate.v_WB : o->v_WB;
  *q_WB = o->estimate.valid > 0.0 ? o->estimate.q_WB : o->q_WB;
#endif
}

/* position PID -> desired acceleration -> desired force F (world), at least a tenth of the
 * weight upward and tilted at most tilt_max; integrates the position error over dt */
static void desired_force(pd_controller* p, const dbc_reference* r, const double p_WB[3],
                          const double v_WB[3], double dt, double F[3]) {
  const pd_config* c = &p->config;
  double a[3], f_xy, f_xy_max;
  int i;
  for (i = 0; i < 3; ++i) {
    const double e_p = r->p_WB[i] - p_WB[i];
    p->integral[i] = clamp(p->integral[i] + c->ki * e_p * dt, -c->integral_limit,
                           c->integral_limit);
    a[i] = r->a_WB[i] + c->kp * e_p + c->kd * (r->v_WB[i] - v_WB[i]) + p->integral[i];
    F[i] = c->mass * a[i];
  }
  F[2] += c->mass * c->gravity;
  if (F[2] < 0.1 * c->mass * c->gravity) F[2] = 0.1 * c->mass * c->gravity;
  f_xy = sqrt(F[0] * F[0] + F[1] * F[1]);
  f_xy_max = tan(c->tilt_max) * F[2];
  if (f_xy > f_xy_max) {
    F[0] *= f_xy_max / f_xy;
    F[1] *= f_xy_max / f_xy;
  }
}

/* desired attitude Rd (row-major, body -> world): z along F, heading yaw */
static void desired_attitude(const double F[3], double yaw, double Rd[3][3]) {
  double zd[3], xc[3], yd[3], xd[3], fn;
  int i;
  fn = norm(F);
  for (i = 0; i < 3; ++i) zd[i] = F[i] / fn;
  xc[0] = cos(yaw);
  xc[1] = sin(yaw);
  xc[2] = 0.0;
  cross(zd, xc, yd);
  fn = norm(yd);
  for (i = 0; i < 3; ++i) yd[i] /= fn;
  cross(yd, zd, xd);
  for (i = 0; i < 3; ++i) {
    Rd[i][0] = xd[i];
    Rd[i][1] = yd[i];
    Rd[i][2] = zd[i];
  }
}

/* e_R = vee(Rd^T R - R^T Rd) / 2, in the body frame */
static void attitude_error(double Rd[3][3], double R[3][3], double e[3]) {
  double M[3][3];
  int i, j, k;
  for (i = 0; i < 3; ++i) {
    for (j = 0; j < 3; ++j) {
      double s = 0.0;
      for (k = 0; k < 3; ++k) s += Rd[k][i] * R[k][j] - R[k][i] * Rd[k][j];
      M[i][j] = 0.5 * s;
    }
  }
  e[0] = M[2][1];
  e[1] = M[0][2];
  e[2] = M[1][0];
}

/* the arm: hold the joint angles of the first encoder sample */
static void hold_arm(pd_controller* p, const dbc_observation* o, double servo_velocity[3]) {
  const pd_config* c = &p->config;
  int i;
  if (!p->hold_set && o->servo_stamp >= 0.0) {
    for (i = 0; i < 3; ++i) p->q_hold[i] = o->servo_q[i];
    p->hold_set = 1;
  }
  for (i = 0; i < 3; ++i) {
    servo_velocity[i] = p->hold_set ? clamp(c->arm_kp * (p->q_hold[i] - o->servo_q[i]),
                                            -c->arm_velocity_limit, c->arm_velocity_limit)
                                    : 0.0;
  }
}

DBC_EXPORT int dbc_update(void* controller, const dbc_observation* o, const dbc_reference* r,
                          dbc_command* cmd, char* error, size_t error_size) {
  pd_controller* p = (pd_controller*)controller;
  const pd_config* c = &p->config;
  double dt = 0.0, F[3], R[3][3], Rd[3][3], e[3];
  const double *p_WB, *v_WB, *q_WB;
  int i;
  if (p == NULL) {
    snprintf(error, error_size, "dbc_update called without an instance");
    return 1;
  }
  if (p->started) dt = clamp(o->t - p->t_prev, 0.0, 0.1);
  p->started = 1;
  p->t_prev = o->t;
  flown_state(o, &p_WB, &v_WB, &q_WB);
  desired_force(p, r, p_WB, v_WB, dt, F);

  /* thrust: the desired force along the current body z */
  rotation(q_WB, R);
  cmd->thrust = clamp(F[0] * R[0][2] + F[1] * R[1][2] + F[2] * R[2][2], 0.0, c->thrust_max);

  /* body rates: attitude P on e_R plus the heading rate, limited */
  desired_attitude(F, r->yaw, Rd);
  attitude_error(Rd, R, e);
  cmd->body_rates[0] = -c->attitude_p * e[0] + R[2][0] * r->yaw_rate;
  cmd->body_rates[1] = -c->attitude_p * e[1] + R[2][1] * r->yaw_rate;
  cmd->body_rates[2] = -c->yaw_p * e[2] + R[2][2] * r->yaw_rate;
  for (i = 0; i < 3; ++i) cmd->body_rates[i] = clamp(cmd->body_rates[i], -c->rate_max, c->rate_max);

  hold_arm(p, o, cmd->servo_velocity);
  return 0;
}

#ifndef PD_CONTROLLER_ABI_V1
/* Starting trimmed (episode.start = trimmed): with the integral on (ki > 0) it starts at
 * the acceleration the trim's thrust needs beyond the PD terms there, as steady flight
 * would have wound it, a_I = T R e_3 / mass - g z_W - (a_d + kd e_v), clamped;
 * the arm holds the trim's joint angles. (The version-1 build leaves dbc_trim out: it
 * starts cold.) */
DBC_EXPORT int dbc_trim(void* controller, const dbc_trim_point* trim) {
  pd_controller* p = (pd_controller*)controller;
  const pd_config* c;
  const dbc_reference* r;
  double R[3][3];
  int i;
  if (p == NULL || trim == NULL) return 0;
  c = &p->config;
  r = &trim->reference;
  rotation(trim->q_WB, R);
  for (i = 0; i < 3; ++i) {
    const double a_trim = trim->thrust * R[i][2] / c->mass - (i == 2 ? c->gravity : 0.0);
    /* the steady force only: a start away from the reference leaves its position error to
     * the P term (on the reference the two agree) */
    const double a_pd = r->a_WB[i] + c->kd * (r->v_WB[i] - trim->v_WB[i]);
    p->integral[i] =
        c->ki > 0.0 ? clamp(a_trim - a_pd, -c->integral_limit, c->integral_limit) : 0.0;
    p->q_hold[i] = trim->servo_q[i];
  }
  p->hold_set = 1;
  return 1;
}
#endif

DBC_EXPORT void dbc_destroy(void* controller) { free(controller); }
