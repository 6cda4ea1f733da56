/* The FMU's lane kernel alone (qw_step_lanes of fmu/src/lanes.c): n vehicles (a multiple of
 * QW_LANES) in hover with 5 m/s of wind, states already in structure-of-arrays form, steps of
 * 2 ms; prints the best of `repeat` runs of `steps` steps in us per vehicle-step. No FMI calls,
 * no gathering from instances: what the batch step adds around it is the difference to
 * BatchPlant.step (benchmarks/plant_step.py, which builds and runs this).
 * Usage: lanes_kernel [n] [steps] [repeat] */
#include "quadrotor.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    const int n = argc > 1 ? atoi(argv[1]) : 1000, steps = argc > 2 ? atoi(argv[2]) : 100,
              repeat = argc > 3 ? atoi(argv[3]) : 5;
    const int groups = (n + QW_LANES - 1) / QW_LANES;
    /* the FMU's default parameters (fmu/variables.py: the paper's vehicle) */
    qw_params p = {.m = 4.34, .J = {0.082, 0.0845, 0.1377}, .dh = 0.315, .dv = -0.007, .rp = 0.165,
                   .chord = 0.018, .Nb = 2.0, .Cla = 5.5, .theta0 = 0.153, .rho = 1.184, .CD0 = 0.008,
                   .C_alpha = 0.002, .K_beta = 0.25, .C_d = 0.1, .g = 9.81, .aero = 1};
    qw_derive(&p);
    double(*st)[QW_NX][QW_LANES] = calloc((size_t)groups, sizeof *st);
    double(*in)[QW_NU][QW_LANES] = calloc((size_t)groups, sizeof *in);
    if (!st || !in) return 1;
    double best = 1e300;
    for (int r = 0; r < repeat; r++) {
        for (int g = 0; g < groups; g++)
            for (int l = 0; l < QW_LANES; l++) {
                for (int i = 0; i < QW_NX; i++) st[g][i][l] = (i == 6 || i == 10 || i == 14) ? 1.0 : 0.0;
                for (int j = 0; j < 4; j++) in[g][j][l] = p.omega_hover;
                in[g][4][l] = 5.0, in[g][5][l] = 1.0, in[g][6][l] = 0.0;
            }
        const double t0 = now();
        for (int k = 0; k < steps; k++)
            for (int g = 0; g < groups; g++) qw_step_lanes(&p, st[g], in[g], 0.002);
        const double t = (now() - t0) / ((double)steps * groups * QW_LANES);
        if (t < best) best = t;
    }
    printf("%.4f\n", best * 1e6);
    free(st);
    free(in);
    return 0;
}
