/* The lane kernel's stand-in in the sanitizer drivers (leak_check.c, state_fuzz.c).
 *
 * fmi2.c's batch entry refers to qw_step_lanes and qw_derivatives_lanes (fmu/src/lanes.c), so a
 * driver must link them; the drivers step single instances through fmi2DoStep only, which never
 * reaches them. Instrumented, lanes.c alone takes about two minutes to compile (its target clones
 * under ASan and UBSan, against 16 s plain), so the drivers link this instead: if a driver ever
 * does reach the lane kernel, it stops here loudly rather than running code the sanitizers do not
 * see. */
#include <stdio.h>
#include <stdlib.h>

#include "quadrotor.h"

static void reached(void) {
    fputs("no_lanes.c: a sanitizer driver reached the lane kernel; link fmu/src/lanes.c instrumented\n", stderr);
    abort();
}

void qw_step_lanes(const qw_params *p, double st[QW_NX][QW_LANES], double in[QW_NU][QW_LANES], double h) {
    (void)p, (void)st, (void)in, (void)h;
    reached();
}

void qw_derivatives_lanes(const qw_params *p, double st[QW_NX][QW_LANES], double in[QW_NU][QW_LANES],
                          double dst[QW_NX][QW_LANES], qw_diag d[QW_LANES]) {
    (void)p, (void)st, (void)in, (void)dst, (void)d;
    reached();
}
