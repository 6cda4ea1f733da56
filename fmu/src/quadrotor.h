/* Quadrotor on SE(3) with the blade-element wind model of Bisheban & Lee.
 *
 * Conventions (docs/model.md section 1): inertial e3 and body b3 point down, R maps body to
 * inertial, Omega is the body angular velocity, rotor j sits at r_j (body) and spins with
 * reaction torque sign (-1)^(j+1).  SI units.
 *
 * State layout st[22]: x[0..2], v[3..5], R[6..14] row-major, Omega[15..17], rotor speeds
 * omega_r[18..21] (rad/s).
 * Input layout  in[19]: commanded rotor speeds omega_1..4 (rad/s), v_w (m/s, inertial) at the centre
 * of mass, then dv_w,j (m/s, inertial) for j = 1..4: the wind at rotor j's hub minus v_w (all zero:
 * a uniform field, and the model is the uniform-wind model to the bit; docs/model.md section 11).
 */
#ifndef QUADROTOR_H
#define QUADROTOR_H

#define QW_NX 22
#define QW_OMR 18 /* first rotor-speed state */
#define QW_NU 19
#define QW_HUB 7 /* first hub-wind offset input: in[QW_HUB + 3 j + i] */

/* no fused multiply-add whatever the importer's flags (GNU modes contract by default, and the lane
 * kernel's AVX2/AVX-512 clones have FMA): the model on one lane (qw_step) and on eight (lanes.c)
 * round alike, so that each lane is bit for bit the scalar step; this covers every file that includes this one */
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

/* constants of the model (model.h) */
#define INFLOW_MAX_ITER 100
#define INFLOW_TOL 1e-14     /* on |G| / (V^2 + u_h^2 + u_3^2); G is O(that scale) */
#define V_TIP_STOPPED 1e-9   /* m/s: below this tip speed the rotor is treated as stopped */
/* m/s (~6 rad/s, 0.7 % of hover): below this tip speed the blade-element/momentum model does not
   hold (advance ratios of 10 and more: the torque P/omega grows like 1/omega); thrust, torque and
   the hub-spring moment fade to zero with (V / V_TIP_LOW)^2, so they stay finite and continuous
   down to a stopped rotor */
#define V_TIP_LOW 1.0

typedef struct {
    double m, J[3], dh, dv, rp, chord, Nb, Cla, theta0, rho, CD0, C_alpha, K_beta, C_d, g;
    double eta[4];                  /* rotor efficiencies on thrust, torque and hub moment, [0, 1] */
    double tau_up, tau_down;        /* s, motor time constants (0: instant on that side) */
    double omega_dot_max;           /* rad/s^2, slew-rate limit (0: none) */
    double omega_min, omega_max;    /* rad/s, the ESC's speed range: commands are clipped to it */
    int aero; /* 0: the plant equals the controller's simplified model (eqs. E3, E4) */
    /* derived by qw_derive */
    double s, Ap, r[4][3], CT_hover, lambda_hover, CT_prime, C_TQ, omega_hover;
} qw_params;

typedef struct {
    double T[4], Q[4], CT[4], lambda[4], alpha[4];
    double F[3], M[3], Delta1[3], Delta2[3];
    double inflow_residual; /* largest scaled residual over the four rotors */
    int inflow_failures;    /* rotors whose solve hit the iteration cap in this evaluation */
} qw_diag;

/* Motor model (eq. motor, docs/model.md section 9): the rotor speed w follows the command clipped to
 * [omega_min, omega_max], c, through dw/dt = sign(e) min(|e| / tau, omega_dot_max), e = c - w, with
 * tau = tau_up when e > 0 and tau_down otherwise; tau = 0 is an instant jump (or a ramp at
 * omega_dot_max when that is set) and omega_dot_max = 0 no slew limit. The command is held over a
 * step, so the solution is exact in closed form: a ramp at the slew limit while |e| > tau
 * omega_dot_max, then the exponential |e| exp(-t / tau). Co-Simulation and the lane kernel use
 * this closed form at the stage times of CF4; Model Exchange integrates the rate. */
double qw_motor_command(const qw_params *p, double cmd);
/* w(t) from w(0) = w0 under the held command cmd, for t >= 0 (t = 0: the speed just after the
 * command arrives: w0 itself, except for an instant rotor, which is at the clipped command). */
double qw_motor_at(const qw_params *p, double w0, double cmd, double t);
/* dw/dt at w under the command cmd (Model Exchange); 0 where the rotor is instant (its speed is the
 * command: qw_motor_at(p, w, cmd, 0)). */
double qw_motor_rate(const qw_params *p, double w, double cmd);
/* exp(-h / (2 tau)) and exp(-h / tau) for each time constant (0 where tau = 0), computed once per
 * step (qw_step) or per group of lanes (the lane kernel) rather than per rotor */
typedef struct {
    double h, up[2], down[2];
} qw_motor_f;
void qw_motor_factors(const qw_params *p, double h, qw_motor_f *f);

/* The speeds a CF4 step of f->h reads of one rotor from w0 under cmd: wn[0] at its start, wn[1]
 * at h/2 and wn[2] at its end: the closed form of qw_motor_at with the factors f (qw_step and the
 * lane kernel, lane by lane, so they agree to the bit). */
void qw_motor_nodes(const qw_params *p, const qw_motor_f *f, double w0, double cmd, double wn[3]);

/* Fills the derived fields (solidity, disc area, rotor positions, hover closed form). */
void qw_derive(qw_params *p);

/* Solves the implicit thrust/inflow pair (eq. CT and the line after it) for one rotor, in
 * velocity form: Lambda = lambda * V is the induced velocity, V = omega r_p the tip speed.
 *   u_h = |(u1, u2)|, u_3 = axial air speed (positive down through the disc), all in m/s.
 * Writes Lambda (m/s) and tau = C_T V^2 (m^2/s^2); returns the iteration count, or -1 when the
 * iteration cap was hit.  *residual is |G(Lambda)| / (V^2 + u_h^2 + u_3^2). */
int qw_inflow(double sCla2, double theta0, double V, double uh, double u3, double *Lambda,
              double *tau, double *residual);

/* Right-hand side: dst = f(st, in), diagnostics into *d (may be NULL). */
void qw_derivatives(const qw_params *p, const double st[QW_NX], const double in[QW_NU],
                    double dst[QW_NX], qw_diag *d);

/* One step of length h of the 4th-order commutator-free Lie-group method (CF4, Celledoni,
 * Marthinsen & Owren 2003): R advances by products of exponentials, so it stays on SO(3). */
void qw_step(const qw_params *p, double st[QW_NX], const double in[QW_NU], double h);

/* qw_step on QW_LANES vehicles with the same parameters at once (fmu/src/lanes.c): st and in are
 * structures of arrays, st[i][l] the state i of vehicle l; bit for bit qw_step on each lane. */
#define QW_LANES 8
void qw_step_lanes(const qw_params *p, double st[QW_NX][QW_LANES], double in[QW_NU][QW_LANES], double h);
/* qw_derivatives on QW_LANES vehicles at once (fmu/src/lanes.c), each lane bit for bit the scalar call */
void qw_derivatives_lanes(const qw_params *p, double st[QW_NX][QW_LANES], double in[QW_NU][QW_LANES],
                          double dst[QW_NX][QW_LANES], qw_diag d[QW_LANES]);

/* sin x and cos x for |x| <= QW_SINCOS_POLY (pi/4) by their Taylor polynomials to x^17 and x^18
 * (truncation below 1e-19 there; rounding within 2 ulp of libm, tests/test_plant_lanes.py), in
 * plain arithmetic so that the lane kernel computes them on every lane at once, where libm's sincos
 * is one call per lane. The arguments met here are small: flapping angles alpha = C_alpha u_h (pi/4
 * at u_h ~ 390 m/s) and rotation angles |h w / 2| of one step (pi/4 at |w| ~ 390 rad/s at 500 Hz).
 * qw_sincos goes to libm beyond pi/4 and for NaN; qw_step and the lane kernel use the same
 * polynomial, so they stay bit for bit equal. */
#define QW_SINCOS_POLY 0.78539816339744828
static inline void qw_sincos_poly(double x, double *s, double *c) {
    const double z = x * x;
    *s = x + x * z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0 + z * (1.0 / 362880.0 +
         z * (-1.0 / 39916800.0 + z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0 +
         z * (1.0 / 355687428096000.0))))))));
    *c = 1.0 + z * (-0.5 + z * (1.0 / 24.0 + z * (-1.0 / 720.0 + z * (1.0 / 40320.0 + z * (-1.0 / 3628800.0 +
         z * (1.0 / 479001600.0 + z * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0 +
         z * (-1.0 / 6402373705728000.0)))))))));
}

/* sin x and cos x: the polynomial on |x| <= QW_SINCOS_POLY, libm elsewhere (and for NaN). */
void qw_sincos(double x, double *s, double *c);

/* ||R^T R - I||_F for the attitude part of st. */
double qw_orthonormality_error(const double st[QW_NX]);

#endif
