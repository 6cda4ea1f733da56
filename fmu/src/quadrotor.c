/* Physics of the quadrotor in wind: eqs. EC1-EC4, vrel, Uewind, Drag, Twind, CT, d_T, alpha,
 * Mewind, Qwind, CQ of Bisheban & Lee, with the corrections of docs/model.md section 2. */
#include "quadrotor.h"

#include <math.h>
#include <string.h>

#define QW_SO3_GAIN 1e4     /* 1/s, rate of the SO(3)-stabilising term of dR (Model Exchange) */

static void cross(const double a[3], const double b[3], double c[3]) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void mat_vec(const double R[9], const double a[3], double out[3]) {
    for (int i = 0; i < 3; i++) out[i] = R[3 * i] * a[0] + R[3 * i + 1] * a[1] + R[3 * i + 2] * a[2];
}

static void mat_t_vec(const double R[9], const double a[3], double out[3]) {
    for (int i = 0; i < 3; i++) out[i] = R[i] * a[0] + R[3 + i] * a[1] + R[6 + i] * a[2];
}

static void mat_mul(const double A[9], const double B[9], double C[9]) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

void qw_sincos(double x, double *s, double *c) {
    if (fabs(x) <= QW_SINCOS_POLY) {
        qw_sincos_poly(x, s, c);
    } else {
        *s = sin(x);
        *c = cos(x);
    }
}

/* exp(hat(w)) by Rodrigues' formula, with series for small angles. */
static void so3_exp(const double w[3], double E[9]) {
    double t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    double a, b;
    if (t2 < 1e-8) { /* truncation error of the series below ~1e-24 */
        a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
        b = 0.5 * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0));
    } else {
        double t = sqrt(t2), sn, cs;
        qw_sincos(t, &sn, &cs);
        a = sn / t;
        b = (1.0 - cs) / t2;
    }
    E[0] = 1.0 - b * (w[1] * w[1] + w[2] * w[2]);
    E[4] = 1.0 - b * (w[0] * w[0] + w[2] * w[2]);
    E[8] = 1.0 - b * (w[0] * w[0] + w[1] * w[1]);
    E[1] = -a * w[2] + b * w[0] * w[1];
    E[3] = a * w[2] + b * w[0] * w[1];
    E[2] = a * w[1] + b * w[0] * w[2];
    E[6] = -a * w[1] + b * w[0] * w[2];
    E[5] = -a * w[0] + b * w[1] * w[2];
    E[7] = a * w[0] + b * w[1] * w[2];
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

/* G(L) = 2 L sqrt(u_h^2 + (L + u_3)^2) - tau(L),  tau(L) = c [theta0 (V^2/3 + u_h^2/2) - (L + u_3) V/2]
 * which is eq. CT times V^2 with lambda = L/V, mu_x = u_h/V, mu_z = u_3/V.  The velocity form
 * stays finite as V -> 0 and in the vortex ring state (L + u_3 -> 0 with u_h = 0). */
static double inflow_G(double c, double th, double V, double uh, double u3, double L, double *dG,
                       double *tau) {
    const double w = L + u3;
    const double q = sqrt(uh * uh + w * w);
    *tau = c * (th * (V * V / 3.0 + 0.5 * uh * uh) - 0.5 * w * V);
    /* |w| / q <= 1, so the middle term is bounded; at q = 0 its limit is taken as 0 */
    *dG = 2.0 * q + (q > 0.0 ? 2.0 * L * w / q : 0.0) + 0.5 * c * V;
    return 2.0 * L * q - *tau;
}

/* qw_inflow from the start L0 (m/s) when it lies inside the initial bracket; NAN: the hover
 * momentum-theory start.  qw_step passes each rotor's solution of the previous stage of the
 * same step (1 ms away), which saves about a third of the iterations and keeps the step a
 * function of its arguments only. */
static int inflow_from(double c, double th, double V, double uh, double u3, double L0, double *Lambda,
                       double *tau, double *residual) {
    const double S = V * V + uh * uh + u3 * u3;
    double dG, t;
    if (!(S > 0.0)) {
        *Lambda = 0.0;
        *tau = 0.0;
        *residual = 0.0;
        return 0;
    }
    /* G -> -inf as L -> -inf and +inf as L -> +inf; G(-sqrt(S)) <= 0 because tau(-sqrt(S)) >= 0.
     * The bracket [lo, hi] starts as [-sqrt(S), +inf) and shrinks with every evaluation. */
    const double a = sqrt(S);
    double lo = -a, hi = INFINITY;
    /* start from momentum theory in hover, lambda = sqrt(C_T / 2), with tau(0) */
    const double tau0 = c * (th * (V * V / 3.0 + 0.5 * uh * uh) - 0.5 * u3 * V);
    double L = (L0 > lo && isfinite(L0)) ? L0 : sqrt(fmax(tau0, 0.0) / 2.0);
    for (int it = 1; it <= INFLOW_MAX_ITER; it++) {
        const double G = inflow_G(c, th, V, uh, u3, L, &dG, &t);
        if (fabs(G) <= INFLOW_TOL * S || hi - lo <= 4e-16 * fmax(fabs(L), a)) {
            *Lambda = L;
            *tau = t;
            *residual = fabs(G) / S;
            return it;
        }
        if (G < 0.0) lo = L; else hi = L;
        double Ln = L - G / dG; /* Newton, safeguarded by the bracket */
        if (!(dG > 0.0) || !(Ln > lo && Ln < hi))
            Ln = isinf(hi) ? L + fmax(fabs(L), a) : 0.5 * (lo + hi); /* expand upward, or bisect */
        L = Ln;
    }
    const double G = inflow_G(c, th, V, uh, u3, L, &dG, &t);
    *Lambda = L;
    *tau = t;
    *residual = fabs(G) / S;
    return -1;
}

int qw_inflow(double c, double th, double V, double uh, double u3, double *Lambda, double *tau,
              double *residual) {
    return inflow_from(c, th, V, uh, u3, NAN, Lambda, tau, residual);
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

/* qw_derivatives at the rotor speeds om[4], with per-rotor inflow starts guess[4] (in/out; NULL:
 * cold starts); dst[QW_OMR..] is the caller's. */
static void derivatives(const qw_params *p, const double st[QW_NX], const double in[QW_NU],
                        const double om4[4], double dst[QW_NX], qw_diag *d, double *guess) {
    const double *v = st + 3, *R = st + 6, *W = st + 15;
    const double e3[3] = {0.0, 0.0, 1.0};
    const double c = 0.5 * p->s * p->Cla;
    const double rel[3] = {in[4] - v[0], in[5] - v[1], in[6] - v[2]}; /* v_w - v, inertial */
    double ub[3], Fb[3] = {0, 0, 0}, Mb[3] = {0, 0, 0}, Mp[3] = {0, 0, 0}, f = 0.0;
    double res_max = 0.0;
    int fails = 0;
    mat_t_vec(R, rel, ub);
    int field = 0; /* a wind field with a gradient: some hub's air differs from the centre's */
    for (int i = QW_HUB; i < QW_NU; i++) field |= in[i] != 0.0;

    for (int j = 0; j < 4; j++) {
        const double *rj = p->r[j];
        double ubj[3] = {ub[0], ub[1], ub[2]}; /* R^T (v_w,j - v): the air at rotor j's hub, body frame */
        if (field) {
            double dub[3];
            mat_t_vec(R, in + QW_HUB + 3 * j, dub);
            for (int i = 0; i < 3; i++) ubj[i] = ub[i] + dub[i];
        }
        const double sgn = (j % 2 == 0) ? 1.0 : -1.0; /* (-1)^(j+1) for rotor j+1 */
        const double om = om4[j], eta = p->eta[j];
        double T, Q, CT, lam, alpha, dj[3], flap[3] = {0, 0, 0}, tmp[3];

        /* controller's model, eqs. E3-E4: T' = C'_T omega^2, Q' = C_TQ T', d = -e3 */
        const double Tp = p->CT_prime * om * om;
        f += Tp;
        cross(rj, e3, tmp);
        for (int i = 0; i < 3; i++) Mp[i] -= tmp[i] * Tp;
        Mp[2] -= sgn * p->C_TQ * Tp;

        if (!p->aero) {
            T = eta * Tp;
            Q = eta * (p->C_TQ * Tp);
            CT = p->CT_hover;
            lam = p->lambda_hover;
            alpha = 0.0;
            dj[0] = 0.0; dj[1] = 0.0; dj[2] = -1.0;
        } else {
            double wxr[3], u[3];
            cross(W, rj, wxr);
            for (int i = 0; i < 3; i++) u[i] = ubj[i] - wxr[i]; /* eq. vrel, corrected sign, at hub j */
            const double uh = sqrt(u[0] * u[0] + u[1] * u[1]); /* m/s-sized: no overflow guard needed */
            const double V = om * p->rp;
            double fade = 1.0; /* low tip speed: see V_TIP_LOW */
            alpha = p->C_alpha * uh; /* eq. alpha */
            if (V < V_TIP_STOPPED) {
                /* a stopped rotor: no thrust, no torque, and no flapping (the blades flap because
                   they turn), so no tilt of the disc and no hub-spring moment */
                T = Q = CT = lam = 0.0;
                alpha = 0.0;
            } else {
                double L, tau, res;
                const double L0 = guess ? guess[j] : NAN;
                if (inflow_from(c, p->theta0, V, uh, u[2], L0, &L, &tau, &res) < 0) fails++;
                if (guess) guess[j] = L;
                if (res > res_max) res_max = res;
                T = eta * (p->rho * p->Ap * tau); /* eq. Twind with C_T = tau / V^2, times eta */
                CT = tau / (V * V);
                lam = L / V;
                /* eq. CQ times V^2: C_T (lambda + mu_z) V^2 + (C_D0 s / 8)(V^2 + 3 u_h^2) */
                Q = eta * (p->rho * p->Ap * p->rp *
                           (tau * (L + u[2]) / V + p->CD0 * p->s / 8.0 * (V * V + 3.0 * uh * uh)));
                if (V < V_TIP_LOW) {
                    fade = (V / V_TIP_LOW) * (V / V_TIP_LOW);
                    T *= fade;
                    Q *= fade;
                }
            }
            /* eq. d_T, corrected sign: the disc tilts downwind; sin(alpha)/u_h = C_alpha sinc(alpha) */
            double sa, cosa;
            qw_sincos(alpha, &sa, &cosa);
            const double sinc = (alpha < 1e-4) ? 1.0 - alpha * alpha / 6.0 : sa / alpha;
            const double ca = (V < V_TIP_STOPPED) ? 0.0 : p->C_alpha;
            dj[0] = ca * sinc * u[0];
            dj[1] = ca * sinc * u[1];
            dj[2] = -cosa;
            /* hub spring (N_b/2) K_beta alpha (d x e3)/|d x e3| = (N_b/2) K_beta C_alpha (u2, -u1, 0) */
            const double kf = (V < V_TIP_STOPPED) ? 0.0 : eta * (fade * 0.5 * p->Nb * p->K_beta * p->C_alpha);
            flap[0] = kf * u[1];
            flap[1] = -kf * u[0];
        }
        double Td[3] = {T * dj[0], T * dj[1], T * dj[2]};
        cross(rj, Td, tmp);
        for (int i = 0; i < 3; i++) {
            Fb[i] += Td[i];
            Mb[i] += tmp[i] + sgn * Q * dj[i] + flap[i]; /* eq. Mewind, every term inside the sum */
        }
        if (d) {
            d->T[j] = T; d->Q[j] = Q; d->CT[j] = CT; d->lambda[j] = lam; d->alpha[j] = alpha;
        }
    }

    double F[3], Re3[3], JW[3], WxJW[3];
    mat_vec(R, Fb, F);
    const double nrel = sqrt(rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]);
    const double kd = p->aero ? p->C_d * nrel : 0.0; /* eq. Drag: D = -C_d |v - v_w| (v - v_w) */
    for (int i = 0; i < 3; i++) F[i] += kd * rel[i] + p->m * p->g * e3[i]; /* eq. Uewind */

    for (int i = 0; i < 3; i++) JW[i] = p->J[i] * W[i];
    cross(W, JW, WxJW);
    dst[0] = v[0]; dst[1] = v[1]; dst[2] = v[2];                          /* eq. EC1 */
    for (int i = 0; i < 3; i++) dst[3 + i] = F[i] / p->m;                /* eq. EC2 */
    /* eq. EC3, dR = R hat(W), plus a term that vanishes on SO(3) and pulls a drifting R back:
     * - (k/2) R (R^T R - I). Model Exchange integrates R as 9 free states; with this term the
     * orthonormality error E = R^T R - I obeys dE/dt = -k E + O(E^2) + [E, hat(W)], so a solver's
     * local errors decay at rate k instead of accumulating (tests/test_fmu_integrator.py). The
     * Co-Simulation integrator (CF4 on SO(3)) does not use dR and is unaffected. */
    double E[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            E[3 * i + j] = R[i] * R[j] + R[3 + i] * R[3 + j] + R[6 + i] * R[6 + j] - (i == j);
    for (int i = 0; i < 3; i++) {
        const double *Ri = R + 3 * i;
        dst[6 + 3 * i + 0] = Ri[1] * W[2] - Ri[2] * W[1];
        dst[6 + 3 * i + 1] = Ri[2] * W[0] - Ri[0] * W[2];
        dst[6 + 3 * i + 2] = Ri[0] * W[1] - Ri[1] * W[0];
        for (int j = 0; j < 3; j++)
            dst[6 + 3 * i + j] -= 0.5 * QW_SO3_GAIN * (Ri[0] * E[j] + Ri[1] * E[3 + j] + Ri[2] * E[6 + j]);
    }
    for (int i = 0; i < 3; i++) dst[15 + i] = (Mb[i] - WxJW[i]) / p->J[i]; /* eq. EC4 */

    if (d) {
        mat_vec(R, e3, Re3);
        for (int i = 0; i < 3; i++) {
            d->F[i] = F[i];
            d->M[i] = Mb[i];
            d->Delta1[i] = (p->m * p->g * e3[i] - f * Re3[i]) - F[i]; /* U'_e - U_e */
            d->Delta2[i] = Mp[i] - Mb[i];                              /* M'_e - M_e */
        }
        d->inflow_residual = res_max;
        d->inflow_failures = fails;
    }
}

void qw_derivatives(const qw_params *p, const double st[QW_NX], const double in[QW_NU],
                    double dst[QW_NX], qw_diag *d) {
    double om[4];
    for (int j = 0; j < 4; j++) {
        om[j] = qw_motor_at(p, st[QW_OMR + j], in[j], 0.0);
        dst[QW_OMR + j] = qw_motor_rate(p, st[QW_OMR + j], in[j]);
    }
    derivatives(p, st, in, om, dst, d, NULL);
}

void qw_step(const qw_params *p, double st[QW_NX], const double in[QW_NU], double h) {
    double k[4][QW_NX], w[4][3], Y[QW_NX], E[9], E2[9], t[3];
    const double *R0 = st + 6;
    double R2[9];
    static const double ce[3] = {0.5, 0.5, 1.0}; /* Euclidean stage coefficients */

    double guess[4] = {NAN, NAN, NAN, NAN}; /* inflow of the previous stage, per rotor */
    double wn[3][4], n3[3]; /* rotor speeds at the stage times 0, h/2, h (eq. motor, exact) */
    qw_motor_f mf;
    qw_motor_factors(p, h, &mf);
    for (int j = 0; j < 4; j++) {
        qw_motor_nodes(p, &mf, st[QW_OMR + j], in[j], n3);
        wn[0][j] = n3[0], wn[1][j] = n3[1], wn[2][j] = n3[2];
    }
    derivatives(p, st, in, wn[0], k[0], NULL, guess);
    memcpy(w[0], st + 15, sizeof w[0]);
    for (int s = 1; s < 4; s++) {
        for (int i = 0; i < 6; i++) Y[i] = st[i] + ce[s - 1] * h * k[s - 1][i];
        for (int i = 15; i < 18; i++) Y[i] = st[i] + ce[s - 1] * h * k[s - 1][i];
        if (s == 1 || s == 2) { /* Y2 = R exp(h/2 w1), Y3 = R exp(h/2 w2) */
            for (int i = 0; i < 3; i++) t[i] = 0.5 * h * w[s - 1][i];
            so3_exp(t, E);
            mat_mul(R0, E, Y + 6);
            if (s == 1) memcpy(R2, Y + 6, sizeof R2);
        } else { /* Y4 = R2 exp(h (w3 - w1/2)) */
            for (int i = 0; i < 3; i++) t[i] = h * (w[2][i] - 0.5 * w[0][i]);
            so3_exp(t, E);
            mat_mul(R2, E, Y + 6);
        }
        derivatives(p, Y, in, wn[s == 3 ? 2 : 1], k[s], NULL, guess);
        memcpy(w[s], Y + 15, sizeof w[s]);
    }
    /* R1 = R exp(h(w1/4 + w2/6 + w3/6 - w4/12)) exp(h(-w1/12 + w2/6 + w3/6 + w4/4)) */
    double A[3], B[3], RA[9];
    for (int i = 0; i < 3; i++) {
        A[i] = h * (w[0][i] / 4.0 + w[1][i] / 6.0 + w[2][i] / 6.0 - w[3][i] / 12.0);
        B[i] = h * (-w[0][i] / 12.0 + w[1][i] / 6.0 + w[2][i] / 6.0 + w[3][i] / 4.0);
    }
    so3_exp(A, E);
    so3_exp(B, E2);
    mat_mul(R0, E, RA);
    mat_mul(RA, E2, st + 6);
    for (int i = 0; i < 6; i++)
        st[i] += h * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]) / 6.0;
    for (int i = 15; i < 18; i++)
        st[i] += h * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]) / 6.0;
    for (int j = 0; j < 4; j++) st[QW_OMR + j] = wn[2][j];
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
