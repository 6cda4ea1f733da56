/* qw_step on QW_LANES vehicles at once: the model of model.h on QW_LANES lanes (a structure of
 * arrays, one lane per vehicle), which the compiler vectorises across vehicles. quadrotor.c
 * instantiates the same model on one lane, so each lane of this kernel is bit for bit qw_step
 * (tests/test_plant_lanes.py).
 *
 * Dispatch: with GCC or Clang on x86-64 the kernel is compiled for AVX-512, AVX2 and baseline
 * x86-64 (target_clones), and the loader picks the widest the CPU has when the library is
 * loaded; other compilers or machines build the baseline only. Any importer that rebuilds the
 * FMU from its sources/ gets the same results. */
#include "quadrotor.h"

#define L QW_LANES
#include "model.h"

#if defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones) && !defined(QW_NO_CLONES)
#define QW_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
#endif
#ifndef QW_CLONES
#define QW_CLONES
#endif

QW_CLONES
void qw_step_lanes(const qw_params *p, double st[QW_NX][QW_LANES], double in[QW_NU][QW_LANES], double h) {
    step_lanes(p, st, in, h);
}

QW_CLONES
void qw_derivatives_lanes(const qw_params *p, double st[QW_NX][QW_LANES], double in[QW_NU][QW_LANES],
                          double dst[QW_NX][QW_LANES], qw_diag d[QW_LANES]) {
    evaluate_lanes(p, st, in, dst, d);
}
