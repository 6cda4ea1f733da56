/* The largest error of qw_sincos_poly (quadrotor.h) against libm's sin and cos, in units of the
 * last place of libm's value, over n + 1 evenly spaced points of [-pi/4, pi/4]; and whether
 * qw_sincos hands arguments beyond pi/4 (and NaN) to libm unchanged.
 * Prints "sin <ulp> cos <ulp> beyond <0|1>". Built with quadrotor.c and the FMU's flags by
 * tests/test_plant_lanes.py (it needs no lane kernel). */
#include "quadrotor.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static double ulps(double got, double ref) {
    const double a = fabs(ref);
    return fabs(got - ref) / (nextafter(a, INFINITY) - a);
}

int main(int argc, char **argv) {
    const long n = argc > 1 ? atol(argv[1]) : 1000000;
    double ws = 0.0, wc = 0.0;
    for (long i = 0; i <= n; i++) {
        const double x = QW_SINCOS_POLY * (2.0 * (double)i / (double)n - 1.0);
        double s, c;
        qw_sincos_poly(x, &s, &c);
        if (x != 0.0 && ulps(s, sin(x)) > ws) ws = ulps(s, sin(x));
        if (ulps(c, cos(x)) > wc) wc = ulps(c, cos(x));
    }
    int beyond = 1;
    const double far[] = {nextafter(QW_SINCOS_POLY, 1.0), -1.0, 2.5, 100.0, -1e6};
    for (size_t i = 0; i < sizeof far / sizeof far[0]; i++) {
        double s, c;
        qw_sincos(far[i], &s, &c);
        beyond &= (s == sin(far[i])) & (c == cos(far[i]));
    }
    double s, c;
    qw_sincos(NAN, &s, &c);
    beyond &= isnan(s) & isnan(c);
    printf("sin %.3f cos %.3f beyond %d\n", ws, wc, beyond);
    return 0;
}
