/* The IMU's bias recursion (quadnn.sensors.imu), one window of n steps for m scalar biases:

       bias[k] = b_k,   b_{k+1} = phi b_k + drive[k],   k = 0 .. n-1

   with b_0 = state on entry and b_n = state on return; drive and bias (n, m) row-major, state (m,).
   Each step rounds the product and the sum once (-ffp-contract=off: no fused multiply-add), as
   numpy's `phi * b + drive` does, so a bias is the same in any batch and on either side of this
   call (tests/test_imu.py checks it against numpy and scipy's lfilter). Before 2026-12-24 this was
   scipy.signal.lfilter, whose import alone cost each process ~0.9 s. */
#include <stdint.h>

void qn_gauss_markov(int64_t n, int64_t m, double phi, const double *drive, double *bias, double *state) {
    for (int64_t k = 0; k < n; k++) {
        const double *d = drive + k * m;
        double *row = bias + k * m;
        for (int64_t j = 0; j < m; j++) {
            row[j] = state[j];
            state[j] = phi * state[j] + d[j];
        }
    }
}
