/* A sum of Fourier modes at a batch of points (quadnn.wind.frozen):

       w(y) = sum_m a_m cos(k_m . y + phi_m),   y = x - c t   (the point in the advected air mass)

   for vehicles b = 0 .. n-1, each with its own M modes, stored mode-major with the vehicles last
   (leading dimension ld >= n, so that a chunk of vehicles is a pointer offset): k (M, 3, ld) 1/m
   and a (M, 3, ld) m/s by component, phi (M, ld) rad; points x (n, P, 3) m, c (3,) m/s, t s;
   out (n, P, 3) m/s.

   The vehicles are the vector lanes: each lane sums its own vehicle's modes in the order
   m = 0 .. M-1 with elementwise operations only, so a vehicle's wind is the same in any batch,
   chunk or lane, and with -ffp-contract=off (no fused multiply-adds) in the SSE2 and the AVX2
   build of the loop alike (target_clones picks one at load time; IEEE elementwise results do not
   depend on the vector width). Double precision throughout.

   The cosine is this file's own, so that the loop vectorises: the phase reduced to r in
   [-pi, pi] by r = theta - n 2 pi (n = theta / 2 pi rounded to nearest; 2 pi in three parts,
   the first two of 32 bits so that n times them is exact for |n| < 2^21, Cody & Waite 1980),
   then a polynomial of degree 9 in r^2 (a least-squares fit of cos(sqrt(s)) on 4000 Chebyshev
   points of s in [0, pi^2]): |error| <= 2e-14 for phases up to 1e6 rad, beyond any wind that
   matters (tests/test_wind_field.py checks it against numpy). */
#include <stdint.h>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define QN_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define QN_CLONES
#endif

#define BLK 64 /* vehicles per block: their positions and sums stay in L1 */
#define QN_MAX_POINTS 8

static const double C[10] = {
    0.999999999999994,       -0.49999999999987549,     0.041666666666250497,
    -0.0013888888883480952,  2.4801586944434887e-05,   -2.7557305666864267e-07,
    2.0876443356145026e-09,  -1.1466245989758103e-11,  4.7403057019601146e-14,
    -1.3711645402161728e-16,
};
static const double INV_TWO_PI = 0.15915494309189535;
static const double TWO_PI_1 = 6.2831853069365025, TWO_PI_2 = 2.4308402025215864e-10, TWO_PI_3 = 8.089064995183803e-21;
static const double ROUND = 6755399441055744.0; /* 1.5 2^52: (x + ROUND) - ROUND rounds x to nearest */

static inline double qn_cos(double theta) {
    const double n = (theta * INV_TWO_PI + ROUND) - ROUND;
    const double r = ((theta - n * TWO_PI_1) - n * TWO_PI_2) - n * TWO_PI_3, s = r * r;
    double p = C[9];
    for (int i = 8; i >= 0; i--) p = p * s + C[i];
    return p;
}

/* The cosine alone, for the test: out[i] = qn_cos(theta[i]). */
void qn_cos_n(int64_t n, const double *theta, double *out) {
    for (int64_t i = 0; i < n; i++) out[i] = qn_cos(theta[i]);
}

/* One block of nb <= BLK vehicles; y (P, 3, BLK) their points in the air, w (P, 3, BLK) the sums. */
QN_CLONES
static void block(int64_t nb, int64_t M, int64_t P, int64_t ld, const double *k, const double *a,
                  const double *phi, const double (*y)[3][BLK], double (*w)[3][BLK]) {
    for (int64_t m = 0; m < M; m++) {
        const double *kx = k + 3 * ld * m, *ky = kx + ld, *kz = ky + ld, *ph = phi + ld * m;
        const double *ax = a + 3 * ld * m, *ay = ax + ld, *az = ay + ld;
        for (int64_t p = 0; p < P; p++) {
            const double *y0 = y[p][0], *y1 = y[p][1], *y2 = y[p][2];
            double *w0 = w[p][0], *w1 = w[p][1], *w2 = w[p][2];
            for (int64_t b = 0; b < nb; b++) {
                const double cs = qn_cos(((ph[b] + kx[b] * y0[b]) + ky[b] * y1[b]) + kz[b] * y2[b]);
                w0[b] += ax[b] * cs;
                w1[b] += ay[b] * cs;
                w2[b] += az[b] * cs;
            }
        }
    }
}

/* 0 on success, 1 if M or P is out of range. */
int qn_modes(int64_t n, int64_t M, int64_t P, int64_t ld, const double *k, const double *a, const double *phi,
             const double *c, double t, const double *x, double *out) {
    if (M < 1 || P < 1 || P > QN_MAX_POINTS) return 1;
    double y[QN_MAX_POINTS][3][BLK], w[QN_MAX_POINTS][3][BLK];
    for (int64_t b0 = 0; b0 < n; b0 += BLK) {
        const int64_t nb = n - b0 < BLK ? n - b0 : BLK;
        for (int64_t b = 0; b < nb; b++)
            for (int64_t p = 0; p < P; p++)
                for (int i = 0; i < 3; i++) {
                    y[p][i][b] = x[3 * (P * (b0 + b) + p) + i] - c[i] * t;
                    w[p][i][b] = 0.0;
                }
        block(nb, M, P, ld, k + b0, a + b0, phi + b0, (const double (*)[3][BLK])y, w);
        for (int64_t b = 0; b < nb; b++)
            for (int64_t p = 0; p < P; p++)
                for (int i = 0; i < 3; i++) out[3 * (P * (b0 + b) + p) + i] = w[p][i][b];
    }
    return 0;
}
