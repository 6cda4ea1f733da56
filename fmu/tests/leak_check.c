/* Runs instantiate / setup / initialise / step / reset / terminate / free cycles on the FMU
 * sources, for AddressSanitizer + LeakSanitizer (python fmu/build.py --sanitize).
 * Exit status 0 and no sanitizer report mean no leak and no invalid access. */
#include <stdio.h>
#include <stdlib.h>

#include "fmi2Functions.h"
#include "variables.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env; (void)name; (void)status; (void)category; (void)message;
}

int main(int argc, char **argv) {
    const int cycles = argc > 1 ? atoi(argv[1]) : 1000;
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    const fmi2ValueReference vr_in[] = {VR_omega_1, VR_omega_2, VR_omega_3, VR_omega_4};
    const fmi2Real w[] = {880.0, 885.0, 878.0, 881.0};
    const fmi2ValueReference vr_m = VR_m;
    const fmi2Real bad = -1.0;
    fmi2Real out;
    const fmi2ValueReference vr_x = VR_x_3;
    for (int k = 0; k < cycles; k++) {
        fmi2Type type = (k % 2) ? fmi2CoSimulation : fmi2ModelExchange;
        fmi2Component c = fmi2Instantiate("leak", type, QW_GUID, "", &cb, fmi2False, fmi2False);
        if (!c) return 2;
        for (int r = 0; r < 3; r++) {
            if (fmi2SetReal(c, &vr_m, 1, &bad) != fmi2Error) return 3; /* rejected, logged */
            if (fmi2DoStep(c, 0.0, 1e-3, fmi2True) != fmi2Error) return 4; /* illegal sequence */
            fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            fmi2SetReal(c, vr_in, 4, w);
            if (type == fmi2CoSimulation) fmi2DoStep(c, 0.0, 2e-3, fmi2True);
            fmi2GetReal(c, &vr_x, 1, &out);
            fmi2Terminate(c);
            fmi2Reset(c);
        }
        fmi2FreeInstance(c);
    }
    printf("%d cycles ok\n", cycles);
    return 0;
}
