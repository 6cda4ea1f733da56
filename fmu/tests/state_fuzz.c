/* Fuzzes fmi2DeSerializeFMUstate with random and mutated blobs (python fmu/build.py --sanitize builds it
 * with AddressSanitizer; tests/test_fmu_errors.py runs it).
 *
 *   state_fuzz CASES SEED
 *
 * Each case is one of: random bytes of the right size; random bytes of a random size; a valid
 * serialised state with 1-8 random bit flips; a valid state with one double replaced by NaN, +-inf, a
 * huge or a tiny value; a valid state with the mode or a Boolean overwritten. The oracle, independent of
 * the FMU's own checks: a blob the FMU accepts (fmi2OK) must hold only finite reals inside the
 * declared [min, max] (variables.h, generated from fmu/variables.py), and restoring it and taking a
 * step must return fmi2OK with finite outputs or fmi2Error, never crash. Exit status 0 with counts
 * printed; 1 with the first case that broke the oracle. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "variables.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env; (void)name; (void)status; (void)category; (void)message;
}

static uint64_t rng_state;
static uint64_t next(void) { /* splitmix64: seeded, reproducible */
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* The reals of a blob start after the magic (4), the GUID (64) and the mode (4). */
#define REALS_AT 72

static int reals_fine(const unsigned char *b, size_t n) {
    if (n < REALS_AT + QW_N_REAL * sizeof(double)) return 0;
    for (int vr = 0; vr < QW_N_REAL; vr++) {
        double v;
        memcpy(&v, b + REALS_AT + vr * sizeof(double), sizeof v);
        if (!isfinite(v) || v < qw_real_min[vr] || v > qw_real_max[vr]) return 0;
        if (qw_real_positive[vr] && !(v > 0.0)) return 0;
    }
    return 1;
}

int main(int argc, char **argv) {
    const long cases = argc > 1 ? atol(argv[1]) : 10000;
    rng_state = argc > 2 ? strtoull(argv[2], NULL, 10) : 1;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("fuzz", fmi2CoSimulation, QW_GUID, "", &cb, fmi2False, fmi2False);
    if (!c) return 2;
    const fmi2ValueReference vr_in[] = {VR_omega_1, VR_omega_2, VR_omega_3, VR_omega_4, VR_vw_1};
    const fmi2Real u[] = {880.0, 885.0, 878.0, 881.0, 3.0};
    fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    fmi2EnterInitializationMode(c);
    fmi2ExitInitializationMode(c);
    fmi2SetReal(c, vr_in, 5, u);
    for (int k = 0; k < 10; k++) fmi2DoStep(c, k * 2e-3, 2e-3, fmi2True);
    fmi2FMUstate good = NULL;
    size_t size = 0;
    if (fmi2GetFMUstate(c, &good) != fmi2OK || fmi2SerializedFMUstateSize(c, good, &size) != fmi2OK) return 2;
    unsigned char *valid = malloc(size), *blob = malloc(2 * size);
    if (!valid || !blob || fmi2SerializeFMUstate(c, good, (fmi2Byte *)valid, size) != fmi2OK) return 2;
    fmi2FMUstate st = NULL;
    if (fmi2DeSerializeFMUstate(c, (fmi2Byte *)valid, size, &st) != fmi2OK) {
        fprintf(stderr, "the valid state is refused\n");
        return 1;
    }
    long accepted = 0, refused = 0, stepped = 0;
    fmi2ValueReference all[QW_N_REAL];
    fmi2Real out[QW_N_REAL];
    for (int i = 0; i < QW_N_REAL; i++) all[i] = (fmi2ValueReference)i;
    for (long k = 0; k < cases; k++) {
        const int kind = (int)(next() % 5);
        size_t n = size;
        memcpy(blob, valid, size);
        if (kind == 0 || kind == 1) { /* random bytes; of a random size for kind 1 */
            if (kind == 1) n = (size_t)(next() % (2 * size));
            for (size_t i = 0; i < n; i++) blob[i] = (unsigned char)next();
            if (next() % 2 && n >= REALS_AT) memcpy(blob, valid, REALS_AT); /* keep magic and GUID */
        } else if (kind == 2) { /* bit flips */
            for (int f = 1 + (int)(next() % 8); f > 0; f--) {
                size_t bit = (size_t)(next() % (8 * size));
                blob[bit / 8] ^= (unsigned char)(1u << (bit % 8));
            }
        } else if (kind == 3) { /* one special double */
            const double special[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 1e-300, -1.0, 0.0, 5.0, 1e16};
            const int vr = (int)(next() % QW_N_REAL);
            memcpy(blob + REALS_AT + vr * sizeof(double), &special[next() % 10], sizeof(double));
        } else { /* the mode, the Booleans, the failure counter and the time (after the reals) */
            const int v = (int)next();
            const size_t at = next() % 2 ? 68 : REALS_AT + QW_N_REAL * sizeof(double) + (next() % 4) * 4;
            if (at + sizeof v <= size) memcpy(blob + at, &v, sizeof v);
        }
        fmi2FMUstate s = NULL;
        if (fmi2DeSerializeFMUstate(c, (fmi2Byte *)blob, n, &s) != fmi2OK) {
            refused++;
            continue;
        }
        accepted++;
        if (!reals_fine(blob, n)) {
            fprintf(stderr, "case %ld (kind %d): fmi2OK for a state with a real outside its range\n", k, kind);
            return 1;
        }
        if (fmi2SetFMUstate(c, s) == fmi2OK) {
            double t;
            memcpy(&t, blob + REALS_AT + QW_N_REAL * sizeof(double) + 2 * sizeof(int), sizeof t);
            fmi2Status r = fmi2DoStep(c, t, 2e-3, fmi2True);
            if (r == fmi2OK) {
                stepped++;
                if (fmi2GetReal(c, all, QW_N_REAL, out) == fmi2OK)
                    for (int i = 0; i < QW_N_REAL; i++)
                        if (!isfinite(out[i])) {
                            fprintf(stderr, "case %ld: fmi2OK step from an accepted state gives %s = %g\n", k,
                                    qw_real_name[i], out[i]);
                            return 1;
                        }
            } else if (r != fmi2Error && r != fmi2Discard) {
                fprintf(stderr, "case %ld: fmi2DoStep returned %d\n", k, (int)r);
                return 1;
            }
        }
        fmi2FreeFMUstate(c, &s);
        fmi2Reset(c); /* leave any error state: the next case starts from a usable instance */
        fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        fmi2EnterInitializationMode(c);
        fmi2ExitInitializationMode(c);
    }
    fmi2FreeFMUstate(c, &st);
    fmi2FreeFMUstate(c, &good);
    fmi2FreeInstance(c);
    free(valid);
    free(blob);
    printf("%ld cases: %ld refused, %ld accepted, %ld of them stepped\n", cases, refused, accepted, stepped);
    return 0;
}
