/* The quadrotor's scalar API (quadrotor.h): the derived parameters, the motor model, and the model
 * of model.h on one lane (one vehicle) for the per-instance CF4 step, the derivatives of Model
 * Exchange with their diagnostics, and the inflow solve. The physics itself is written once, in
 * model.h; lanes.c runs the same on QW_LANES vehicles at once. */
#include "quadrotor.h"

#include <math.h>
#include <string.h>

#define L 1 /* the model on one lane: one vehicle */
#include "model.h"

void qw_sincos(double x, double *s, double *c) {
    if (fabs(x) <= QW_SINCOS_POLY) {
        qw_sincos_poly(x, s, c);
    } else {
        *s = sin(x);
        *c = cos(x);
    }
}

void qw_derive(qw_params *p) {
    const double dh = p->dh, dv = p->dv;
    const double r[4][3] = {{dh, 0, dv}, {0, -dh, dv}, {-dh, 0, dv}, {0, dh, dv}};
    memcpy(p->r, r, sizeof r);
    p->s = p->Nb * p->chord / (M_PI * p->rp); /* solidity */
    p->Ap = M_PI * p->rp * p->rp;             /* disc area (printed (pi r_p)^2 is a typo) */
    /* hover in still air: C_T = c (theta0/3 - lambda/2), lambda = sqrt(C_T/2), c = s a / 2
     * => 2 lambda^2 + (c/2) lambda - c theta0/3 = 0, positive root */
    const double c = 0.5 * p->s * p->Cla;
    const double lam = (-0.5 * c + sqrt(0.25 * c * c + 8.0 * c * p->theta0 / 3.0)) / 4.0;
    p->lambda_hover = lam;
    p->CT_hover = 2.0 * lam * lam;
    p->CT_prime = p->CT_hover * p->rho * p->Ap * p->rp * p->rp;
    p->C_TQ = p->rp * (p->CT_hover * lam + p->CD0 * p->s / 8.0) / p->CT_hover;
    p->omega_hover = sqrt(p->m * p->g / (4.0 * p->CT_prime));
}

double qw_motor_command(const qw_params *p, double cmd) {
    return cmd < p->omega_min ? p->omega_min : (cmd > p->omega_max ? p->omega_max : cmd);
}

double qw_motor_at(const qw_params *p, double w0, double cmd, double t) {
    const double c = qw_motor_command(p, cmd), e = c - w0, S = p->omega_dot_max;
    if (e == 0.0) return c;
    const double tau = e > 0.0 ? p->tau_up : p->tau_down;
    const double sg = e > 0.0 ? 1.0 : -1.0, a = fabs(e);
    if (tau == 0.0 && S == 0.0) return c; /* an instant rotor */
    if (t <= 0.0) return w0;
    if (tau == 0.0) { /* a ramp at the slew limit */
        const double rem = a - S * t;
        return rem > 0.0 ? c - sg * rem : c;
    }
    if (S > 0.0 && a > S * tau) { /* the slew limit binds until |e| = S tau, at t1 */
        const double t1 = (a - S * tau) / S;
        if (t <= t1) return c - sg * (a - S * t);
        return c - sg * (S * tau) * exp(-(t - t1) / tau);
    }
    return c - e * exp(-t / tau);
}

double qw_motor_rate(const qw_params *p, double w, double cmd) {
    const double e = qw_motor_command(p, cmd) - w, S = p->omega_dot_max;
    const double tau = e > 0.0 ? p->tau_up : p->tau_down;
    if (e == 0.0 || (tau == 0.0 && S == 0.0)) return 0.0;
    const double sg = e > 0.0 ? 1.0 : -1.0;
    if (tau == 0.0) return sg * S;
    const double r = fabs(e) / tau;
    return sg * ((S > 0.0 && r > S) ? S : r);
}

void qw_motor_factors(const qw_params *p, double h, qw_motor_f *f) {
    f->h = h;
    f->up[0] = p->tau_up > 0.0 ? exp(-0.5 * h / p->tau_up) : 0.0;
    f->up[1] = p->tau_up > 0.0 ? exp(-h / p->tau_up) : 0.0;
    f->down[0] = p->tau_down > 0.0 ? exp(-0.5 * h / p->tau_down) : 0.0;
    f->down[1] = p->tau_down > 0.0 ? exp(-h / p->tau_down) : 0.0;
}

void qw_motor_nodes(const qw_params *p, const qw_motor_f *f, double w0, double cmd, double wn[3]) {
    const double c = qw_motor_command(p, cmd), e = c - w0, S = p->omega_dot_max;
    const double tau = e > 0.0 ? p->tau_up : p->tau_down;
    if (e == 0.0 || (tau == 0.0 && S == 0.0)) { /* at the command, or an instant rotor */
        wn[0] = wn[1] = wn[2] = c;
        return;
    }
    if (tau == 0.0 || (S > 0.0 && fabs(e) > S * tau)) { /* a ramp at the slew limit: the general form */
        wn[0] = w0;
        wn[1] = qw_motor_at(p, w0, cmd, 0.5 * f->h);
        wn[2] = qw_motor_at(p, w0, cmd, f->h);
        return;
    }
    const double *E = e > 0.0 ? f->up : f->down; /* c - sign(e) |e| exp(-t / tau) = c - e exp(-t / tau) */
    wn[0] = w0;
    wn[1] = c - e * E[0];
    wn[2] = c - e * E[1];
}

/* A double[n] is a double[n][1]: the scalar API's arrays are the model's arrays of one lane */
#define LANE1(x) ((double(*)[1])(x))

int qw_inflow(double c, double th, double V, double uh, double u3, double *Lambda, double *tau,
              double *residual) {
    const lane Vl = {V}, uhl = {uh}, u3l = {u3};
    const mask go = {1};
    lane Lam = {NAN}, t, res;
    long long its[1];
    inflow_lanes(c, th, Vl, uhl, u3l, go, Lam, t, 1, its, res);
    *Lambda = Lam[0];
    *tau = t[0];
    *residual = res[0];
    return (int)its[0];
}

void qw_derivatives(const qw_params *p, const double st[QW_NX], const double in[QW_NU],
                    double dst[QW_NX], qw_diag *d) {
    evaluate_lanes(p, LANE1(st), LANE1(in), LANE1(dst), d);
}

void qw_step(const qw_params *p, double st[QW_NX], const double in[QW_NU], double h) {
    step_lanes(p, LANE1(st), LANE1(in), h);
}

double qw_orthonormality_error(const double st[QW_NX]) {
    const double *R = st + 6;
    double e = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = R[i] * R[j] + R[3 + i] * R[3 + j] + R[6 + i] * R[6 + j] - (i == j);
            e += s * s;
        }
    return sqrt(e);
}
