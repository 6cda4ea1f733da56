/* qw_step on QW_LANES vehicles at once: the same CF4 step and model as quadrotor.c, on a
 * structure of arrays (every quantity is a row of QW_LANES doubles, one lane per vehicle), so
 * that the compiler vectorises each line across vehicles.
 *
 * Every lane performs, operation for operation, what qw_step performs for that vehicle (same
 * expressions, same order; the build keeps -ffp-contract=off, so no fused multiply-add merges
 * two roundings), and the result is bit for bit the per-instance step's
 * (tests/test_plant_lanes.py). Data-dependent branches become selects; the Newton inflow solve
 * keeps its lanes in step with a mask: a lane that has converged keeps its value while the
 * others iterate, so each lane's iterates are those of the scalar solve. sin and cos (of the
 * flapping angle, per rotor and stage, and in the exponentials of CF4) are the polynomial of
 * quadrotor.h on every lane at once; a lane whose argument is beyond its range (a tumbling
 * vehicle) gets libm's, as qw_step does.
 *
 * Dispatch: with GCC or Clang on x86-64 the kernel is compiled for AVX-512, AVX2 and baseline
 * x86-64 (target_clones), and the loader picks the widest the CPU has when the library is
 * loaded; other compilers or machines build the baseline only. Any importer that rebuilds the
 * FMU from its sources/ gets the same results. */
#include "quadrotor.h"

#include <math.h>
#include <string.h>

/* (quadrotor.h turns fused multiply-add off: a contracted lane would round differently from qw_step) */

#define L QW_LANES
#define LANES for (int l = 0; l < L; l++)

#if defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones) && !defined(QW_NO_CLONES)
#define QW_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
#endif
#ifndef QW_CLONES
#define QW_CLONES
#endif


typedef double lane[L];
typedef long long mask[L]; /* 0 or 1, as wide as a double: masks and values share the vector lanes */

/* the helpers are inlined into the cloned kernel, so they are compiled for its instruction set */
#if defined(__GNUC__) || defined(__clang__)
#define INLINE static inline __attribute__((always_inline))
#else
#define INLINE static inline
#endif

/* fmax for the values it meets here (finite, or NaN only on a lane already lost): a compare and a
 * select, which vectorise, where fmax is a libm call on baseline x86-64 */
#define MAX(a, b) ((a) > (b) ? (a) : (b))

/* inflow_from of quadrotor.c on every lane where go[l]; L0 in Lam (NAN: cold), result in Lam, tau */
INLINE void inflow_lanes(double c, double th, const lane V, const lane uh, const lane u3, const mask go, lane Lam,
                         lane tau) {
    lane S, a, lo, hi, x;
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
            const double dG = 2.0 * q + (q > 0.0 ? 2.0 * x[l] * w / qs : 0.0) + 0.5 * c * V[l];
            const double G = 2.0 * x[l] * q - t;
            /* the iteration cap: the scalar solve evaluates once more after its last update */
            const long long stop = (it > INFLOW_MAX_ITER) | (fabs(G) <= INFLOW_TOL * S[l]) |
                                   (hi[l] - lo[l] <= 4e-16 * MAX(fabs(x[l]), a[l]));
            const long long neg = G < 0.0;
            const double nlo = neg ? x[l] : lo[l], nhi = neg ? hi[l] : x[l];
            const double Lt = x[l] - G / dG; /* Newton, safeguarded by the bracket */
            const long long ok = (dG > 0.0) & (Lt > nlo) & (Lt < nhi);
            const double Ln = ok ? Lt : (isinf(nhi) ? x[l] + MAX(fabs(x[l]), a[l]) : 0.5 * (nlo + nhi));
            const long long fin = (!done[l]) & stop, upd = (!done[l]) & (!stop);
            Lam[l] = fin ? x[l] : Lam[l];
            tau[l] = fin ? t : tau[l];
            lo[l] = upd ? nlo : lo[l];
            hi[l] = upd ? nhi : hi[l];
            x[l] = upd ? Ln : x[l];
            done[l] = done[l] | stop;
            left += !done[l];
        }
    }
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

/* one rotor's force and moment (body frame) added into Fb, Mb: the loop body of derivatives() */
INLINE void rotor_lanes(const qw_params *p, int j, lane ub[3], lane W[3], const lane om, lane guess,
                               lane Fb[3], lane Mb[3]) {
    const double *rj = p->r[j];
    const double sgn = (j % 2 == 0) ? 1.0 : -1.0;
    const double c = 0.5 * p->s * p->Cla, eta = p->eta[j];
    lane T, Q, dj[3], flap[3], u[3], uh, V, fade, alpha, Lam, tau;
    mask go;
    if (!p->aero) {
        LANES {
            const double Tp = p->CT_prime * om[l] * om[l];
            T[l] = eta * Tp;
            Q[l] = eta * (p->C_TQ * Tp);
            dj[0][l] = 0.0; dj[1][l] = 0.0; dj[2][l] = -1.0;
            flap[0][l] = 0.0; flap[1][l] = 0.0;
        }
    } else {
        LANES {
            u[0][l] = ub[0][l] - (W[1][l] * rj[2] - W[2][l] * rj[1]); /* eq. vrel: u_b - W x r_j */
            u[1][l] = ub[1][l] - (W[2][l] * rj[0] - W[0][l] * rj[2]);
            u[2][l] = ub[2][l] - (W[0][l] * rj[1] - W[1][l] * rj[0]);
            uh[l] = sqrt(u[0][l] * u[0][l] + u[1][l] * u[1][l]);
            V[l] = om[l] * p->rp;
            go[l] = !(V[l] < V_TIP_STOPPED);
            Lam[l] = guess[l];
        }
        inflow_lanes(c, p->theta0, V, uh, u[2], go, Lam, tau);
        LANES {
            const int run = go[l];
            guess[l] = run ? Lam[l] : guess[l];
            double Tl = eta * (p->rho * p->Ap * tau[l]);
            double Ql = eta * (p->rho * p->Ap * p->rp *
                               (tau[l] * (Lam[l] + u[2][l]) / V[l] + p->CD0 * p->s / 8.0 *
                                (V[l] * V[l] + 3.0 * uh[l] * uh[l])));
            const double fd = (V[l] / V_TIP_LOW) * (V[l] / V_TIP_LOW);
            const int low = V[l] < V_TIP_LOW;
            fade[l] = (run && low) ? fd : 1.0;
            Tl = low ? Tl * fd : Tl;
            Ql = low ? Ql * fd : Ql;
            T[l] = run ? Tl : 0.0;
            Q[l] = run ? Ql : 0.0;
            alpha[l] = run ? p->C_alpha * uh[l] : 0.0;
        }
        lane sn, si, cs;
        LANES qw_sincos_poly(alpha[l], &si[l], &cs[l]);
        sincos_rest(alpha, si, cs);
        LANES sn[l] = (alpha[l] < 1e-4) ? 1.0 - alpha[l] * alpha[l] / 6.0 : si[l] / alpha[l];
        LANES {
            const double ca = go[l] ? p->C_alpha : 0.0;
            dj[0][l] = ca * sn[l] * u[0][l];
            dj[1][l] = ca * sn[l] * u[1][l];
            dj[2][l] = -cs[l];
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
        Mb[0][l] += m0 + sgn * Q[l] * dj[0][l] + flap[0][l];
        Mb[1][l] += m1 + sgn * Q[l] * dj[1][l] + flap[1][l];
        Mb[2][l] += m2 + sgn * Q[l] * dj[2][l] + 0.0; /* flap[2] = 0 in quadrotor.c */
    }
}

/* the parts of derivatives() that CF4 reads: dx, dv and dOmega (not dR) */
INLINE void derivatives_lanes(const qw_params *p, lane st[QW_NX], lane in[QW_NU], lane om[4], lane dst[QW_NX],
                                     lane guess[4]) {
    lane *v = st + 3, *R = st + 6, *W = st + 15;
    lane rel[3], ub[3], Fb[3], Mb[3];
    for (int i = 0; i < 3; i++) LANES rel[i][l] = in[4 + i][l] - v[i][l];
    for (int i = 0; i < 3; i++) {
        LANES ub[i][l] = R[i][l] * rel[0][l] + R[3 + i][l] * rel[1][l] + R[6 + i][l] * rel[2][l];
        LANES Fb[i][l] = 0.0;
        LANES Mb[i][l] = 0.0;
    }
    mask field; /* per lane, as quadrotor.c: some hub offset nonzero */
    LANES field[l] = 0;
    for (int i = QW_HUB; i < QW_NU; i++) LANES field[l] |= in[i][l] != 0.0;
    int any = 0;
    LANES any |= field[l];
    for (int j = 0; j < 4; j++) {
        if (!any) {
            rotor_lanes(p, j, ub, W, om[j], guess[j], Fb, Mb);
            continue;
        }
        lane ubj[3], *dw = in + QW_HUB + 3 * j;
        for (int i = 0; i < 3; i++)
            LANES {
                const double d = R[i][l] * dw[0][l] + R[3 + i][l] * dw[1][l] + R[6 + i][l] * dw[2][l];
                ubj[i][l] = field[l] ? ub[i][l] + d : ub[i][l];
            }
        rotor_lanes(p, j, ubj, W, om[j], guess[j], Fb, Mb);
    }
    const double e3[3] = {0.0, 0.0, 1.0};
    LANES {
        const double nrel = sqrt(rel[0][l] * rel[0][l] + rel[1][l] * rel[1][l] + rel[2][l] * rel[2][l]);
        const double kd = p->aero ? p->C_d * nrel : 0.0;
        for (int i = 0; i < 3; i++) {
            double F = R[3 * i][l] * Fb[0][l] + R[3 * i + 1][l] * Fb[1][l] + R[3 * i + 2][l] * Fb[2][l];
            F += kd * rel[i][l] + p->m * p->g * e3[i];
            dst[i][l] = v[i][l];
            dst[3 + i][l] = F / p->m;
        }
        const double JW0 = p->J[0] * W[0][l], JW1 = p->J[1] * W[1][l], JW2 = p->J[2] * W[2][l];
        const double c0 = W[1][l] * JW2 - W[2][l] * JW1, c1 = W[2][l] * JW0 - W[0][l] * JW2,
                     c2 = W[0][l] * JW1 - W[1][l] * JW0;
        dst[15][l] = (Mb[0][l] - c0) / p->J[0];
        dst[16][l] = (Mb[1][l] - c1) / p->J[1];
        dst[17][l] = (Mb[2][l] - c2) / p->J[2];
    }
}

QW_CLONES
void qw_step_lanes(const qw_params *p, double st[QW_NX][QW_LANES], double in[QW_NU][QW_LANES], double h) {
    lane k[4][QW_NX], w[4][3], Y[QW_NX], E[9], E2[9], t[3], R2[9], guess[4];
    lane *R0 = st + 6;
    static const double ce[3] = {0.5, 0.5, 1.0};
    for (int j = 0; j < 4; j++) LANES guess[j][l] = NAN;
    lane wn[3][4]; /* rotor speeds at the stage times 0, h/2, h: the scalar motor model on each lane */
    qw_motor_f mf;
    qw_motor_factors(p, h, &mf);
    for (int j = 0; j < 4; j++) LANES {
        double n3[3];
        qw_motor_nodes(p, &mf, st[QW_OMR + j][l], in[j][l], n3);
        wn[0][j][l] = n3[0], wn[1][j][l] = n3[1], wn[2][j][l] = n3[2];
    }
    derivatives_lanes(p, st, in, wn[0], k[0], guess);
    memcpy(w[0], st[15], sizeof w[0]);
    for (int s = 1; s < 4; s++) {
        for (int i = 0; i < 18; i++) {
            if (i >= 6 && i < 15) continue;
            LANES Y[i][l] = st[i][l] + ce[s - 1] * h * k[s - 1][i][l];
        }
        if (s == 1 || s == 2) {
            for (int i = 0; i < 3; i++) LANES t[i][l] = 0.5 * h * w[s - 1][i][l];
            exp_lanes(t, E);
            mat_mul_lanes(R0, E, Y + 6);
            if (s == 1) memcpy(R2, Y + 6, sizeof R2);
        } else {
            for (int i = 0; i < 3; i++) LANES t[i][l] = h * (w[2][i][l] - 0.5 * w[0][i][l]);
            exp_lanes(t, E);
            mat_mul_lanes(R2, E, Y + 6);
        }
        derivatives_lanes(p, Y, in, wn[s == 3 ? 2 : 1], k[s], guess);
        memcpy(w[s], Y[15], sizeof w[s]);
    }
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
