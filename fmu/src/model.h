/* The model, written once, on L vehicles at a time: eqs. EC1-EC4, vrel, Uewind, Drag, Twind, CT,
 * d_T, alpha, Mewind, Qwind, CQ of Bisheban & Lee with the corrections of docs/model.md section 2,
 * and the CF4 step. Every quantity is a row of L doubles, one lane per vehicle (a structure of
 * arrays), so that the compiler vectorises each line across vehicles.
 *
 * The one description of the physics: a file that defines L (a positive integer) and includes this
 * one gets the model as static inline functions on L lanes. quadrotor.c includes it with L = 1 for
 * the per-instance step, the derivatives of Model Exchange and the diagnostics; lanes.c with
 * L = QW_LANES for the lane kernel. A double[n] is laid out as a double[n][1], so the scalar API
 * passes its arrays as one lane. Each lane computes what the one-lane instance computes for that
 * vehicle, operation for operation (no fused multiply-add: quadrotor.h), so the kernel is bit for
 * bit the per-instance step (tests/test_plant_lanes.py).
 *
 * Data-dependent branches are selects; the Newton inflow solve keeps its lanes in step with a
 * mask: a lane that has converged keeps its value while the others iterate, so each lane's iterates
 * are its own solve's. sin and cos (of the flapping angle, per rotor and stage, and in the
 * exponentials of CF4) are the polynomial of quadrotor.h on every lane at once; a lane whose
 * argument is beyond its range (a tumbling vehicle) gets libm's. */
#ifndef QW_MODEL_H
#define QW_MODEL_H

#include "quadrotor.h"

#include <math.h>
#include <string.h>

#ifndef L
#error "define L, the lanes, before including model.h"
#endif

#define LANES for (int l = 0; l < L; l++)
#define QW_SO3_GAIN 1e4 /* 1/s, rate of the SO(3)-stabilising term of dR (Model Exchange) */

typedef double lane[L];
typedef long long mask[L]; /* 0 or 1, as wide as a double: masks and values share the vector lanes */

/* the helpers are inlined into their callers (the cloned lane kernel: compiled for its instruction set) */
#if defined(__GNUC__) || defined(__clang__)
#define INLINE static inline __attribute__((always_inline))
#else
#define INLINE static inline
#endif

/* fmax for the values it meets here (finite, or NaN only on a lane already lost): a compare and a
 * select, which vectorise, where fmax is a libm call on baseline x86-64 */
#define MAX(a, b) ((a) > (b) ? (a) : (b))

/* What the derivatives report besides dst (diag = 1), per lane: qw_diag's fields. */
typedef struct {
    lane T[4], Q[4], CT[4], lambda[4], alpha[4], F[3], M[3], Delta1[3], Delta2[3], residual;
    long long failures[L];
} diag_lanes;

/* The implicit thrust/inflow pair (eq. CT and the line after it) on every lane where go[l], in
 * velocity form: Lambda = lambda V (m/s) the induced velocity, V = omega r_p the tip speed, u_h =
 * |(u1, u2)| and u_3 the axial air speed (positive down through the disc), m/s; c = s C_la / 2.
 *   G(L) = 2 L sqrt(u_h^2 + (L + u_3)^2) - tau(L),  tau(L) = c [theta0 (V^2/3 + u_h^2/2) - (L + u_3) V/2]
 * is eq. CT times V^2 with lambda = L/V, mu_x = u_h/V, mu_z = u_3/V; the velocity form stays finite
 * as V -> 0 and in the vortex ring state (L + u_3 -> 0 with u_h = 0). G -> -inf as L -> -inf and +inf
 * as L -> +inf, and G(-sqrt(S)) <= 0 (S = V^2 + u_h^2 + u_3^2): the bracket [lo, hi] starts as
 * [-sqrt(S), +inf) and shrinks with every evaluation; Newton steps, safeguarded by it (expand upward
 * or bisect). The start: Lam[l] (the rotor's solution of the previous stage of the same step, 1 ms
 * away, which saves about a third of the iterations) where it lies inside the bracket, else (NAN:
 * cold) momentum theory in hover, lambda = sqrt(C_T / 2) with tau(0). Writes Lam and tau (tau = C_T
 * V^2, m^2/s^2); with want, its[l] = the evaluations (-1: the cap was hit; 0: S = 0) and res[l] =
 * |G(Lambda)| / S. */
INLINE void inflow_lanes(double c, double th, const lane V, const lane uh, const lane u3, const mask go, lane Lam,
                         lane tau, const int want, long long its[L], lane res) {
    lane S, a, lo, hi, x, Gf;
    mask done;
    long long left = 0;
    LANES {
        S[l] = V[l] * V[l] + uh[l] * uh[l] + u3[l] * u3[l];
        a[l] = sqrt(S[l]);
        lo[l] = -a[l];
        hi[l] = INFINITY;
        const double tau0 = c * (th * (V[l] * V[l] / 3.0 + 0.5 * uh[l] * uh[l]) - 0.5 * u3[l] * V[l]);
        const double L0 = Lam[l];
        x[l] = (L0 > lo[l] && isfinite(L0)) ? L0 : sqrt(MAX(tau0, 0.0) / 2.0);
        const long long empty = !(S[l] > 0.0);
        done[l] = (!go[l]) | empty;
        tau[l] = 0.0; /* a stopped rotor's (not read) and the S = 0 case's */
        Lam[l] = (go[l] & empty) ? 0.0 : Lam[l];
        Gf[l] = 0.0;
        its[l] = 0;
        left += !done[l];
    }
    /* one Newton/bisection update per pass on every lane not yet done (bitwise & and |, no branch) */
    for (int it = 1; it <= INFLOW_MAX_ITER + 1 && left; it++) {
        left = 0;
        LANES {
            const double w = x[l] + u3[l];
            const double q = sqrt(uh[l] * uh[l] + w * w);
            const double t = c * (th * (V[l] * V[l] / 3.0 + 0.5 * uh[l] * uh[l]) - 0.5 * w * V[l]);
            const double qs = q > 0.0 ? q : 1.0;
            /* |w| / q <= 1, so the middle term is bounded; at q = 0 its limit is taken as 0 */
            const double dG = 2.0 * q + (q > 0.0 ? 2.0 * x[l] * w / qs : 0.0) + 0.5 * c * V[l];
            const double G = 2.0 * x[l] * q - t;
            /* the iteration cap: after its last update the solve evaluates once more, and stops */
            const long long stop = (it > INFLOW_MAX_ITER) | (fabs(G) <= INFLOW_TOL * S[l]) |
                                   (hi[l] - lo[l] <= 4e-16 * MAX(fabs(x[l]), a[l]));
            const long long neg = G < 0.0;
            const double nlo = neg ? x[l] : lo[l], nhi = neg ? hi[l] : x[l];
            const double Lt = x[l] - G / dG;
            const long long ok = (dG > 0.0) & (Lt > nlo) & (Lt < nhi);
            const double Ln = ok ? Lt : (isinf(nhi) ? x[l] + MAX(fabs(x[l]), a[l]) : 0.5 * (nlo + nhi));
            const long long fin = (!done[l]) & stop, upd = (!done[l]) & (!stop);
            Lam[l] = fin ? x[l] : Lam[l];
            tau[l] = fin ? t : tau[l];
            if (want) {
                Gf[l] = fin ? G : Gf[l];
                its[l] = fin ? (it > INFLOW_MAX_ITER ? -1 : it) : its[l];
            }
            lo[l] = upd ? nlo : lo[l];
            hi[l] = upd ? nhi : hi[l];
            x[l] = upd ? Ln : x[l];
            done[l] = done[l] | stop;
            left += !done[l];
        }
    }
    LANES res[l] = (want && S[l] > 0.0) ? fabs(Gf[l]) / S[l] : 0.0;
}

/* the lanes that qw_sincos sends to libm (|x| > QW_SINCOS_POLY, or NaN): s and c hold the
 * polynomial's values, every lane's; those lanes get libm's instead (a tumbling vehicle only) */
INLINE void sincos_rest(const lane x, lane s, lane c) {
    long long far = 0;
    LANES far |= !(fabs(x[l]) <= QW_SINCOS_POLY);
    if (far)
        for (int l = 0; l < L; l++)
            if (!(fabs(x[l]) <= QW_SINCOS_POLY)) qw_sincos(x[l], &s[l], &c[l]);
}

/* exp(hat(w)) by Rodrigues' formula, with series for small angles (truncation error below ~1e-24) */
INLINE void exp_lanes(lane w[3], lane E[9]) {
    lane aa, bb, t2;
    LANES t2[l] = w[0][l] * w[0][l] + w[1][l] * w[1][l] + w[2][l] * w[2][l];
    lane t, sn, cs;
    LANES {
        t[l] = sqrt(t2[l]);
        qw_sincos_poly(t[l], &sn[l], &cs[l]);
    }
    sincos_rest(t, sn, cs);
    LANES {
        const int small = t2[l] < 1e-8;
        aa[l] = small ? 1.0 - t2[l] / 6.0 * (1.0 - t2[l] / 20.0) : sn[l] / t[l];
        bb[l] = small ? 0.5 * (1.0 - t2[l] / 12.0 * (1.0 - t2[l] / 30.0)) : (1.0 - cs[l]) / t2[l];
    }
    LANES {
        const double a = aa[l], b = bb[l], w0 = w[0][l], w1 = w[1][l], w2 = w[2][l];
        E[0][l] = 1.0 - b * (w1 * w1 + w2 * w2);
        E[4][l] = 1.0 - b * (w0 * w0 + w2 * w2);
        E[8][l] = 1.0 - b * (w0 * w0 + w1 * w1);
        E[1][l] = -a * w2 + b * w0 * w1;
        E[3][l] = a * w2 + b * w0 * w1;
        E[2][l] = a * w1 + b * w0 * w2;
        E[6][l] = -a * w1 + b * w0 * w2;
        E[5][l] = -a * w0 + b * w1 * w2;
        E[7][l] = a * w0 + b * w1 * w2;
    }
}

INLINE void mat_mul_lanes(lane A[9], lane B[9], lane C[9]) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            LANES C[3 * i + j][l] = A[3 * i][l] * B[j][l] + A[3 * i + 1][l] * B[3 + j][l] + A[3 * i + 2][l] * B[6 + j][l];
}

/* Rotor j's force and moment (body frame) added into Fb, Mb; ub the air at its hub (body frame,
 * R^T (v_w,j - v)), om its speed, guess its inflow start (in/out); with d, its diagnostics. */
INLINE void rotor_lanes(const qw_params *p, int j, lane ub[3], lane W[3], const lane om, lane guess, lane Fb[3],
                        lane Mb[3], diag_lanes *d) {
    const double *rj = p->r[j];
    const double sgn = (j % 2 == 0) ? 1.0 : -1.0; /* (-1)^(j+1) for rotor j+1 */
    const double c = 0.5 * p->s * p->Cla, eta = p->eta[j];
    lane T, Q, dj[3], flap[3], u[3], uh, V, fade, alpha, Lam, tau, res;
    long long its[L];
    mask go;
    if (!p->aero) { /* the controller's model, eqs. E3-E4: T' = C'_T omega^2, Q' = C_TQ T', d = -e3 */
        LANES {
            const double Tp = p->CT_prime * om[l] * om[l];
            T[l] = eta * Tp;
            Q[l] = eta * (p->C_TQ * Tp);
            dj[0][l] = 0.0; dj[1][l] = 0.0; dj[2][l] = -1.0;
            flap[0][l] = 0.0; flap[1][l] = 0.0;
        }
        if (d) LANES {
            d->CT[j][l] = p->CT_hover;
            d->lambda[j][l] = p->lambda_hover;
            d->alpha[j][l] = 0.0;
        }
    } else {
        LANES {
            u[0][l] = ub[0][l] - (W[1][l] * rj[2] - W[2][l] * rj[1]); /* eq. vrel, corrected sign: u_b - W x r_j */
            u[1][l] = ub[1][l] - (W[2][l] * rj[0] - W[0][l] * rj[2]);
            u[2][l] = ub[2][l] - (W[0][l] * rj[1] - W[1][l] * rj[0]);
            uh[l] = sqrt(u[0][l] * u[0][l] + u[1][l] * u[1][l]); /* m/s-sized: no overflow guard needed */
            V[l] = om[l] * p->rp;
            /* below V_TIP_STOPPED a stopped rotor: no thrust, no torque, and no flapping (the blades
               flap because they turn), so no tilt of the disc and no hub-spring moment */
            go[l] = !(V[l] < V_TIP_STOPPED);
            Lam[l] = guess[l];
        }
        inflow_lanes(c, p->theta0, V, uh, u[2], go, Lam, tau, d != NULL, its, res);
        LANES {
            const int run = go[l];
            guess[l] = run ? Lam[l] : guess[l];
            double Tl = eta * (p->rho * p->Ap * tau[l]); /* eq. Twind with C_T = tau / V^2, times eta */
            /* eq. CQ times V^2: C_T (lambda + mu_z) V^2 + (C_D0 s / 8)(V^2 + 3 u_h^2) */
            double Ql = eta * (p->rho * p->Ap * p->rp *
                               (tau[l] * (Lam[l] + u[2][l]) / V[l] + p->CD0 * p->s / 8.0 *
                                (V[l] * V[l] + 3.0 * uh[l] * uh[l])));
            const double fd = (V[l] / V_TIP_LOW) * (V[l] / V_TIP_LOW); /* low tip speed: see V_TIP_LOW */
            const int low = V[l] < V_TIP_LOW;
            fade[l] = (run && low) ? fd : 1.0;
            Tl = low ? Tl * fd : Tl;
            Ql = low ? Ql * fd : Ql;
            T[l] = run ? Tl : 0.0;
            Q[l] = run ? Ql : 0.0;
            alpha[l] = run ? p->C_alpha * uh[l] : 0.0; /* eq. alpha */
        }
        if (d) LANES {
            d->CT[j][l] = go[l] ? tau[l] / (V[l] * V[l]) : 0.0;
            d->lambda[j][l] = go[l] ? Lam[l] / V[l] : 0.0;
            d->alpha[j][l] = alpha[l];
            d->residual[l] = (go[l] && res[l] > d->residual[l]) ? res[l] : d->residual[l];
            d->failures[l] += go[l] && its[l] < 0;
        }
        /* eq. d_T, corrected sign: the disc tilts downwind; sin(alpha)/u_h = C_alpha sinc(alpha) */
        lane sn, si, cs;
        LANES qw_sincos_poly(alpha[l], &si[l], &cs[l]);
        sincos_rest(alpha, si, cs);
        LANES sn[l] = (alpha[l] < 1e-4) ? 1.0 - alpha[l] * alpha[l] / 6.0 : si[l] / alpha[l];
        LANES {
            const double ca = go[l] ? p->C_alpha : 0.0;
            dj[0][l] = ca * sn[l] * u[0][l];
            dj[1][l] = ca * sn[l] * u[1][l];
            dj[2][l] = -cs[l];
            /* hub spring (N_b/2) K_beta alpha (d x e3)/|d x e3| = (N_b/2) K_beta C_alpha (u2, -u1, 0) */
            const double kf = go[l] ? eta * (fade[l] * 0.5 * p->Nb * p->K_beta * p->C_alpha) : 0.0;
            flap[0][l] = kf * u[1][l];
            flap[1][l] = -kf * u[0][l];
        }
    }
    LANES {
        const double T0 = T[l] * dj[0][l], T1 = T[l] * dj[1][l], T2 = T[l] * dj[2][l];
        const double m0 = rj[1] * T2 - rj[2] * T1, m1 = rj[2] * T0 - rj[0] * T2, m2 = rj[0] * T1 - rj[1] * T0;
        Fb[0][l] += T0;
        Fb[1][l] += T1;
        Fb[2][l] += T2;
        /* eq. Mewind, every term inside the sum */
        Mb[0][l] += m0 + sgn * Q[l] * dj[0][l] + flap[0][l];
        Mb[1][l] += m1 + sgn * Q[l] * dj[1][l] + flap[1][l];
        Mb[2][l] += m2 + sgn * Q[l] * dj[2][l] + 0.0; /* the hub-spring moment has no b3 part */
    }
    if (d) LANES {
        d->T[j][l] = T[l];
        d->Q[j][l] = Q[l];
    }
}

/* dst = f(st, in) at the rotor speeds om[4] (dst[QW_OMR..] is the caller's), with per-rotor inflow
 * starts guess[4] (in/out; NAN: cold). With dR, also the attitude's rate dst[6..14] (Model
 * Exchange; CF4 reads dx, dv and dOmega only); with d, the diagnostics. */
INLINE void derivatives_lanes(const qw_params *p, lane st[QW_NX], lane in[QW_NU], lane om[4], lane dst[QW_NX],
                              lane guess[4], const int dR, diag_lanes *d) {
    lane *v = st + 3, *R = st + 6, *W = st + 15;
    lane rel[3], ub[3], Fb[3], Mb[3];
    for (int i = 0; i < 3; i++) LANES rel[i][l] = in[4 + i][l] - v[i][l]; /* v_w - v, inertial */
    for (int i = 0; i < 3; i++) {
        LANES ub[i][l] = R[i][l] * rel[0][l] + R[3 + i][l] * rel[1][l] + R[6 + i][l] * rel[2][l];
        LANES Fb[i][l] = 0.0;
        LANES Mb[i][l] = 0.0;
    }
    if (d) LANES {
        d->residual[l] = 0.0;
        d->failures[l] = 0;
    }
    mask field; /* a wind field with a gradient: some hub's air differs from the centre's */
    LANES field[l] = 0;
    for (int i = QW_HUB; i < QW_NU; i++) LANES field[l] |= in[i][l] != 0.0;
    int any = 0;
    LANES any |= field[l];
    for (int j = 0; j < 4; j++) {
        if (!any) {
            rotor_lanes(p, j, ub, W, om[j], guess[j], Fb, Mb, d);
            continue;
        }
        lane ubj[3], *dw = in + QW_HUB + 3 * j; /* R^T (v_w,j - v): the air at rotor j's hub, body frame */
        for (int i = 0; i < 3; i++)
            LANES {
                const double dub = R[i][l] * dw[0][l] + R[3 + i][l] * dw[1][l] + R[6 + i][l] * dw[2][l];
                ubj[i][l] = field[l] ? ub[i][l] + dub : ub[i][l];
            }
        rotor_lanes(p, j, ubj, W, om[j], guess[j], Fb, Mb, d);
    }
    const double e3[3] = {0.0, 0.0, 1.0};
    LANES {
        const double nrel = sqrt(rel[0][l] * rel[0][l] + rel[1][l] * rel[1][l] + rel[2][l] * rel[2][l]);
        const double kd = p->aero ? p->C_d * nrel : 0.0; /* eq. Drag: D = -C_d |v - v_w| (v - v_w) */
        for (int i = 0; i < 3; i++) {
            double F = R[3 * i][l] * Fb[0][l] + R[3 * i + 1][l] * Fb[1][l] + R[3 * i + 2][l] * Fb[2][l];
            F += kd * rel[i][l] + p->m * p->g * e3[i]; /* eq. Uewind */
            dst[i][l] = v[i][l];                      /* eq. EC1 */
            dst[3 + i][l] = F / p->m;                 /* eq. EC2 */
            if (d) d->F[i][l] = F;
        }
        const double JW0 = p->J[0] * W[0][l], JW1 = p->J[1] * W[1][l], JW2 = p->J[2] * W[2][l];
        const double c0 = W[1][l] * JW2 - W[2][l] * JW1, c1 = W[2][l] * JW0 - W[0][l] * JW2,
                     c2 = W[0][l] * JW1 - W[1][l] * JW0;
        dst[15][l] = (Mb[0][l] - c0) / p->J[0]; /* eq. EC4 */
        dst[16][l] = (Mb[1][l] - c1) / p->J[1];
        dst[17][l] = (Mb[2][l] - c2) / p->J[2];
    }
    /* eq. EC3, dR = R hat(W), plus a term that vanishes on SO(3) and pulls a drifting R back:
     * - (k/2) R (R^T R - I). Model Exchange integrates R as 9 free states; with this term the
     * orthonormality error E = R^T R - I obeys dE/dt = -k E + O(E^2) + [E, hat(W)], so a solver's
     * local errors decay at rate k instead of accumulating (tests/test_fmu_integrator.py). The
     * Co-Simulation integrator (CF4 on SO(3)) does not use dR and is unaffected. */
    if (dR) LANES {
        double E[9];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                E[3 * i + j] = R[i][l] * R[j][l] + R[3 + i][l] * R[3 + j][l] + R[6 + i][l] * R[6 + j][l] - (i == j);
        for (int i = 0; i < 3; i++) {
            const double Ri0 = R[3 * i][l], Ri1 = R[3 * i + 1][l], Ri2 = R[3 * i + 2][l];
            dst[6 + 3 * i + 0][l] = Ri1 * W[2][l] - Ri2 * W[1][l];
            dst[6 + 3 * i + 1][l] = Ri2 * W[0][l] - Ri0 * W[2][l];
            dst[6 + 3 * i + 2][l] = Ri0 * W[1][l] - Ri1 * W[0][l];
            for (int j = 0; j < 3; j++)
                dst[6 + 3 * i + j][l] -= 0.5 * QW_SO3_GAIN * (Ri0 * E[j] + Ri1 * E[3 + j] + Ri2 * E[6 + j]);
        }
    }
    /* Delta_1 = U'_e - U_e, Delta_2 = M'_e - M_e: the controller's model (eqs. E3-E4: T'_j = C'_T
     * omega_j^2 along -b3, Q'_j = C_TQ T'_j) minus the plant's */
    if (d) LANES {
        double f = 0.0, Mp[3] = {0.0, 0.0, 0.0};
        for (int j = 0; j < 4; j++) {
            const double *rj = p->r[j], sgn = (j % 2 == 0) ? 1.0 : -1.0;
            const double Tp = p->CT_prime * om[j][l] * om[j][l];
            const double rxe3[3] = {rj[1] * e3[2] - rj[2] * e3[1], rj[2] * e3[0] - rj[0] * e3[2],
                                    rj[0] * e3[1] - rj[1] * e3[0]};
            f += Tp;
            for (int i = 0; i < 3; i++) Mp[i] -= rxe3[i] * Tp;
            Mp[2] -= sgn * p->C_TQ * Tp;
        }
        for (int i = 0; i < 3; i++) {
            const double Re3 = R[3 * i][l] * e3[0] + R[3 * i + 1][l] * e3[1] + R[3 * i + 2][l] * e3[2];
            d->M[i][l] = Mb[i][l];
            d->Delta1[i][l] = (p->m * p->g * e3[i] - f * Re3) - d->F[i][l];
            d->Delta2[i][l] = Mp[i] - Mb[i][l];
        }
    }
}

/* One step of length h of the 4th-order commutator-free Lie-group method (CF4, Celledoni,
 * Marthinsen & Owren 2003) on every lane: R advances by products of exponentials, so it stays on
 * SO(3); the rotor speeds are the motor model's closed form at the stage times. */
INLINE void step_lanes(const qw_params *p, lane st[QW_NX], lane in[QW_NU], double h) {
    lane k[4][QW_NX], w[4][3], Y[QW_NX], E[9], E2[9], t[3], R2[9], guess[4];
    lane *R0 = st + 6;
    static const double ce[3] = {0.5, 0.5, 1.0}; /* Euclidean stage coefficients */
    for (int j = 0; j < 4; j++) LANES guess[j][l] = NAN; /* inflow of the previous stage, per rotor */
    lane wn[3][4]; /* rotor speeds at the stage times 0, h/2, h (eq. motor, exact), the scalar model per lane */
    qw_motor_f mf;
    qw_motor_factors(p, h, &mf);
    for (int j = 0; j < 4; j++) LANES {
        double n3[3];
        qw_motor_nodes(p, &mf, st[QW_OMR + j][l], in[j][l], n3);
        wn[0][j][l] = n3[0], wn[1][j][l] = n3[1], wn[2][j][l] = n3[2];
    }
    derivatives_lanes(p, st, in, wn[0], k[0], guess, 0, NULL);
    memcpy(w[0], st[15], sizeof w[0]);
    for (int s = 1; s < 4; s++) {
        for (int i = 0; i < 18; i++) {
            if (i >= 6 && i < 15) continue;
            LANES Y[i][l] = st[i][l] + ce[s - 1] * h * k[s - 1][i][l];
        }
        if (s == 1 || s == 2) { /* Y2 = R exp(h/2 w1), Y3 = R exp(h/2 w2) */
            for (int i = 0; i < 3; i++) LANES t[i][l] = 0.5 * h * w[s - 1][i][l];
            exp_lanes(t, E);
            mat_mul_lanes(R0, E, Y + 6);
            if (s == 1) memcpy(R2, Y + 6, sizeof R2);
        } else { /* Y4 = R2 exp(h (w3 - w1/2)) */
            for (int i = 0; i < 3; i++) LANES t[i][l] = h * (w[2][i][l] - 0.5 * w[0][i][l]);
            exp_lanes(t, E);
            mat_mul_lanes(R2, E, Y + 6);
        }
        derivatives_lanes(p, Y, in, wn[s == 3 ? 2 : 1], k[s], guess, 0, NULL);
        memcpy(w[s], Y[15], sizeof w[s]);
    }
    /* R1 = R exp(h(w1/4 + w2/6 + w3/6 - w4/12)) exp(h(-w1/12 + w2/6 + w3/6 + w4/4)) */
    lane A[3], B[3], RA[9];
    for (int i = 0; i < 3; i++)
        LANES {
            A[i][l] = h * (w[0][i][l] / 4.0 + w[1][i][l] / 6.0 + w[2][i][l] / 6.0 - w[3][i][l] / 12.0);
            B[i][l] = h * (-w[0][i][l] / 12.0 + w[1][i][l] / 6.0 + w[2][i][l] / 6.0 + w[3][i][l] / 4.0);
        }
    exp_lanes(A, E);
    exp_lanes(B, E2);
    mat_mul_lanes(R0, E, RA);
    mat_mul_lanes(RA, E2, st + 6);
    for (int i = 0; i < 18; i++) {
        if (i >= 6 && i < 15) continue;
        LANES st[i][l] += h * (k[0][i][l] + 2.0 * k[1][i][l] + 2.0 * k[2][i][l] + k[3][i][l]) / 6.0;
    }
    for (int j = 0; j < 4; j++) LANES st[QW_OMR + j][l] = wn[2][j][l];
}

/* The model evaluated at the state st under the inputs in, as Model Exchange and a read of the
 * derivatives see it: dst = f(st, in) with the attitude's rate, the rotors at their speeds just
 * after the command (qw_motor_at at t = 0), cold inflow starts (so the result is a function of st
 * and in only), and lane l's diagnostics into d[l] (qw_derivatives on one lane; the lane kernel's
 * qw_derivatives_lanes after a batch step, so that reading the derivatives costs no scalar call). */
INLINE void evaluate_lanes(const qw_params *p, lane st[QW_NX], lane in[QW_NU], lane dst[QW_NX], qw_diag *d) {
    lane om[4], guess[4];
    diag_lanes dl;
    for (int j = 0; j < 4; j++) LANES {
        om[j][l] = qw_motor_at(p, st[QW_OMR + j][l], in[j][l], 0.0);
        dst[QW_OMR + j][l] = qw_motor_rate(p, st[QW_OMR + j][l], in[j][l]);
        guess[j][l] = NAN;
    }
    derivatives_lanes(p, st, in, om, dst, guess, 1, d ? &dl : NULL);
    if (!d) return;
    LANES {
        for (int j = 0; j < 4; j++) {
            d[l].T[j] = dl.T[j][l]; d[l].Q[j] = dl.Q[j][l]; d[l].CT[j] = dl.CT[j][l];
            d[l].lambda[j] = dl.lambda[j][l]; d[l].alpha[j] = dl.alpha[j][l];
        }
        for (int i = 0; i < 3; i++) {
            d[l].F[i] = dl.F[i][l]; d[l].M[i] = dl.M[i][l];
            d[l].Delta1[i] = dl.Delta1[i][l]; d[l].Delta2[i] = dl.Delta2[i][l];
        }
        d[l].inflow_residual = dl.residual[l];
        d[l].inflow_failures = (int)dl.failures[l];
    }
}

#endif
