/* FMI 2.0 glue for the QuadrotorWind model: Model Exchange and Co-Simulation in one binary.
 * The physics lives in model.h (through quadrotor.c's scalar API); this file only stores
 * variables, checks the call sequence and the inputs, and maps the value array onto the physics
 * structs. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "quadrotor.h"
#include "variables.h"

typedef enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INIT = 1 << 1,
    ST_STEP = 1 << 2,   /* Co-Simulation: step complete */
    ST_EVENT = 1 << 3,  /* Model Exchange: event mode */
    ST_CONT = 1 << 4,   /* Model Exchange: continuous-time mode */
    ST_TERMINATED = 1 << 5,
    ST_ERROR = 1 << 6,
} State;

#define ST_RUNNING (ST_STEP | ST_EVENT | ST_CONT)
#define ST_READABLE (ST_INIT | ST_RUNNING | ST_TERMINATED | ST_ERROR)

typedef struct {
    fmi2CallbackFunctions cb;
    char *name;
    fmi2Type type;
    State state;
    int log_calls;
    double r[QW_N_REAL];
    int boolean[QW_N_BOOLEAN];
    int inflow_failures;
    qw_params p;
    double time;
    int dirty; /* outputs and derivatives are stale */
} Instance;

static void log_msg(Instance *c, fmi2Status status, const char *category, const char *fmt, ...) {
    if (!c || !c->cb.logger) return;
    if (status == fmi2OK && !c->log_calls) return;
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    for (char *s = buf; *s; s++)
        if (*s == '%') *s = ' '; /* importers treat the message as a format string */
    c->cb.logger(c->cb.componentEnvironment, c->name, status, category, buf);
}

#define ERR(c, ...) (log_msg((c), fmi2Error, "logStatusError", __VA_ARGS__), fmi2Error)

static int allowed(Instance *c, const char *fn, int states) {
    if (!c) return 0;
    if (c->state & states) {
        log_msg(c, fmi2OK, "logCalls", "%s", fn);
        return 1;
    }
    static const char *names[] = {"Instantiated", "InitializationMode", "StepComplete",
                                  "EventMode", "ContinuousTimeMode", "Terminated", "Error"};
    int k = 0;
    while (k < 6 && !(c->state & (1 << k))) k++;
    log_msg(c, fmi2Error, "logStatusError", "%s: illegal call sequence in state %s", fn, names[k]);
    return 0;
}

static void load_params(Instance *c) {
    const double *r = c->r;
    qw_params *p = &c->p;
    p->m = r[VR_m];
    p->J[0] = r[VR_J_11]; p->J[1] = r[VR_J_22]; p->J[2] = r[VR_J_33];
    p->dh = r[VR_d_h]; p->dv = r[VR_d_v]; p->rp = r[VR_r_p]; p->chord = r[VR_chord];
    p->Nb = r[VR_N_b]; p->Cla = r[VR_C_la]; p->theta0 = r[VR_theta_0]; p->rho = r[VR_rho];
    p->CD0 = r[VR_C_D0]; p->C_alpha = r[VR_C_alpha]; p->K_beta = r[VR_K_beta]; p->C_d = r[VR_C_d];
    p->g = r[VR_g];
    for (int j = 0; j < 4; j++) p->eta[j] = r[VR_eta_1 + j];
    p->tau_up = r[VR_tau_up]; p->tau_down = r[VR_tau_down]; p->omega_dot_max = r[VR_omega_dot_max];
    p->omega_min = r[VR_omega_min]; p->omega_max = r[VR_omega_max];
    p->aero = c->boolean[VRB_aero];
    qw_derive(p);
    c->r[VR_C_T_prime] = p->CT_prime;
    c->r[VR_C_TQ] = p->C_TQ;
    c->r[VR_omega_hover] = p->omega_hover;
}

static void load_initial_state(Instance *c) {
    memcpy(c->r + VR_x_1, c->r + VR_x0_1, 3 * sizeof(double));
    memcpy(c->r + VR_v_1, c->r + VR_v0_1, 3 * sizeof(double));
    memcpy(c->r + VR_R_11, c->r + VR_R0_11, 9 * sizeof(double));
    memcpy(c->r + VR_Omega_1, c->r + VR_Omega0_1, 3 * sizeof(double));
    /* each rotor starts spinning at its command, clipped to the ESC's range (eq. motor) */
    for (int j = 0; j < 4; j++) c->r[VR_omega_r_1 + j] = qw_motor_command(&c->p, c->r[VR_omega_1 + j]);
}

/* The diagnostics *d of the model evaluation whose derivatives are already in c->r[VR_der_x_1 ..]
 * into c's outputs (the one place that maps qw_diag to value references); c's outputs are then
 * current. */
static void store_outputs(Instance *c, const qw_diag *d) {
    for (int j = 0; j < 4; j++) {
        c->r[VR_T_1 + j] = d->T[j];
        c->r[VR_Q_1 + j] = d->Q[j];
        c->r[VR_C_T_1 + j] = d->CT[j];
        c->r[VR_lambda_1 + j] = d->lambda[j];
        c->r[VR_alpha_1 + j] = d->alpha[j];
    }
    for (int i = 0; i < 3; i++) {
        c->r[VR_F_1 + i] = d->F[i];
        c->r[VR_M_1 + i] = d->M[i];
        c->r[VR_Delta1_1 + i] = d->Delta1[i];
        c->r[VR_Delta2_1 + i] = d->Delta2[i];
    }
    c->r[VR_inflow_residual] = d->inflow_residual;
    if (d->inflow_failures) {
        c->inflow_failures += d->inflow_failures;
        log_msg(c, fmi2Warning, "logStatusWarning",
                "inflow solve hit its iteration cap on %d rotor(s) at t=%g", d->inflow_failures,
                c->time);
    }
    c->dirty = 0;
}

static void update_outputs(Instance *c) {
    if (!c->dirty) return;
    qw_diag d;
    qw_derivatives(&c->p, c->r + VR_x_1, c->r + VR_omega_1, c->r + VR_der_x_1, &d);
    store_outputs(c, &d);
}

static void set_defaults(Instance *c) {
    memcpy(c->r, qw_real_start, sizeof c->r);
    memcpy(c->boolean, qw_boolean_start, sizeof c->boolean);
    c->inflow_failures = 0;
    c->time = 0.0;
    c->dirty = 1;
    load_params(c);
    load_initial_state(c);
}

/* Checks that need all parameters together; names the offending variable. */
/* ||R^T R - I||_F of the row-major 3x3 matrix R, and its determinant in *det. */
static double rotation_error(const double *R, double *det) {
    double e = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = R[i] * R[j] + R[3 + i] * R[3 + j] + R[6 + i] * R[6 + j] - (i == j);
            e += s * s;
        }
    *det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
           R[2] * (R[3] * R[7] - R[4] * R[6]);
    return sqrt(e);
}

/* Why the parameters in r[] do not fit together (written to why, returns 1), or 0: the checks on
 * more than one parameter that fmi2SetReal of a tunable one, initialisation and a restored state
 * share. */
static int params_problem(const double *r, char *why, size_t n) {
    if (!(r[VR_omega_min] <= r[VR_omega_max]))
        return snprintf(why, n, "omega_min = %g must be <= omega_max = %g", r[VR_omega_min], r[VR_omega_max]), 1;
    return 0;
}

static fmi2Status check_consistency(Instance *c) {
    double det;
    char why[200];
    if (params_problem(c->r, why, sizeof why)) return ERR(c, "%s", why);
    const double e = rotation_error(c->r + VR_R0_11, &det);
    if (!(e < 1e-9) || !(det > 0.0))
        return ERR(c, "R0_11..R0_33 must form a rotation matrix (||R0^T R0 - I|| = %g, det = %g)",
                   e, det);
    if (!(c->p.CT_prime > 0.0) || !isfinite(c->p.omega_hover))
        return ERR(c, "theta_0, C_la, N_b, chord, r_p give no hover thrust (C_T_prime = %g)",
                   c->p.CT_prime);
    return fmi2OK;
}

/* ---------------------------------------------------------------- common functions */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t n,
                               const fmi2String categories[]) {
    Instance *c = (Instance *)comp;
    if (!c) return fmi2Error;
    c->log_calls = 0;
    if (on) {
        c->log_calls = (n == 0);
        if (n && !categories) return ERR(c, "fmi2SetDebugLogging: NULL categories");
        for (size_t i = 0; i < n; i++)
            if (categories[i] && strcmp(categories[i], "logCalls") == 0) c->log_calls = 1;
    }
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String location, const fmi2CallbackFunctions *cb,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)location;
    (void)visible;
    if (!cb || !cb->logger) return NULL;
    if (!name || !guid || strcmp(guid, QW_GUID) != 0) {
        cb->logger(cb->componentEnvironment, name ? name : "?", fmi2Error, "logStatusError",
                   "fmi2Instantiate: GUID does not match this model");
        return NULL;
    }
    Instance *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->cb = *cb;
    c->name = malloc(strlen(name) + 1);
    if (!c->name) {
        free(c);
        return NULL;
    }
    strcpy(c->name, name);
    c->type = type;
    c->log_calls = loggingOn ? 1 : 0;
    c->state = ST_INSTANTIATED;
    set_defaults(c);
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (!c) return;
    free(c->name);
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDefined, fmi2Real tol,
                               fmi2Real start, fmi2Boolean stopDefined, fmi2Real stop) {
    (void)tolDefined; (void)tol; (void)stopDefined; (void)stop;
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2SetupExperiment", ST_INSTANTIATED)) return fmi2Error;
    if (!isfinite(start)) return ERR(c, "fmi2SetupExperiment: startTime is not finite");
    c->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2EnterInitializationMode", ST_INSTANTIATED)) return fmi2Error;
    c->state = ST_INIT;
    load_params(c);
    load_initial_state(c);
    c->dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2ExitInitializationMode", ST_INIT)) return fmi2Error;
    load_params(c);
    load_initial_state(c);
    if (check_consistency(c) != fmi2OK) {
        c->state = ST_ERROR;
        return fmi2Error;
    }
    c->dirty = 1;
    update_outputs(c);
    c->state = (c->type == fmi2CoSimulation) ? ST_STEP : ST_EVENT;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2Terminate", ST_RUNNING | ST_INIT)) return fmi2Error;
    c->state = ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2Reset", ~0)) return fmi2Error;
    set_defaults(c);
    c->state = ST_INSTANTIATED;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                       fmi2Real value[]) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2GetReal", ST_READABLE)) return fmi2Error;
    if (n && (!vr || !value)) return ERR(c, "fmi2GetReal: NULL array");
    if (c->state == ST_INIT) {
        load_params(c);
        load_initial_state(c);
        c->dirty = 1;
    }
    /* the derivatives and diagnostics (der_*, T .. inflow_residual) cost one model evaluation;
     * reading only states, inputs and parameters does not trigger it */
    for (size_t i = 0; i < n; i++)
        if (vr[i] >= VR_der_x_1 && vr[i] <= VR_inflow_residual) {
            update_outputs(c);
            break;
        }
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= QW_N_REAL) return ERR(c, "fmi2GetReal: unknown value reference %u", vr[i]);
        value[i] = c->r[vr[i]];
        if (!isfinite(value[i]))
            return ERR(c, "fmi2GetReal: %s is not finite (%g) at t=%g", qw_real_name[vr[i]], value[i], c->time);
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                          fmi2Integer value[]) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2GetInteger", ST_READABLE)) return fmi2Error;
    if (n && (!vr || !value)) return ERR(c, "fmi2GetInteger: NULL array");
    update_outputs(c);
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VRI_inflow_failures)
            return ERR(c, "fmi2GetInteger: unknown value reference %u", vr[i]);
        value[i] = c->inflow_failures;
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                          fmi2Boolean value[]) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2GetBoolean", ST_READABLE)) return fmi2Error;
    if (n && (!vr || !value)) return ERR(c, "fmi2GetBoolean: NULL array");
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= QW_N_BOOLEAN) return ERR(c, "fmi2GetBoolean: unknown value reference %u", vr[i]);
        value[i] = c->boolean[vr[i]];
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                         fmi2String value[]) {
    (void)vr; (void)value;
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2GetString", ST_READABLE)) return fmi2Error;
    return n ? ERR(c, "fmi2GetString: the model has no string variables") : fmi2OK;
}

/* Whether v is a value the variable vr (a known reference) may take: finite, positive where it
 * must be, within its bounds. fmi2SetReal says which of these failed. */
static int value_fine(fmi2ValueReference vr, double v) {
    return isfinite(v) && !(qw_real_positive[vr] && !(v > 0.0)) && v >= qw_real_min[vr] && v <= qw_real_max[vr];
}

/* Why v is not a value variable vr accepts, written to why (returns 1), or 0 when value_fine: the one
 * message of fmi2SetReal and of a restored FMU state. */
static int value_problem(fmi2ValueReference vr, double v, char *why, size_t n) {
    const char *name = qw_real_name[vr];
    if (value_fine(vr, v)) return 0;
    if (!isfinite(v)) snprintf(why, n, "%s = %g is not finite", name, v);
    else if (qw_real_positive[vr] && !(v > 0.0)) snprintf(why, n, "%s = %g must be > 0", name, v);
    else snprintf(why, n, "%s = %g is outside [%g, %g]", name, v, qw_real_min[vr], qw_real_max[vr]);
    return 1;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real value[]) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2SetReal", ST_INSTANTIATED | ST_INIT | ST_RUNNING)) return fmi2Error;
    if (n && (!vr || !value)) return ERR(c, "fmi2SetReal: NULL array");
    const int before_init = c->state & (ST_INSTANTIATED | ST_INIT);
    /* tunable parameters change between steps (Co-Simulation) and in event mode (Model Exchange) */
    const int tunable_now = c->state & (ST_STEP | ST_EVENT);
    int params = 0;
    /* check everything first: a rejected call changes nothing */
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= QW_N_REAL) return ERR(c, "fmi2SetReal: unknown value reference %u", vr[i]);
        const char *name = qw_real_name[vr[i]];
        const int kind = qw_real_kind[vr[i]];
        if (kind != QW_PARAM && kind != QW_INPUT)
            return ERR(c, "fmi2SetReal: %s is not a parameter or an input", name);
        if (kind == QW_PARAM && !before_init && !qw_real_tunable[vr[i]])
            return ERR(c, "fmi2SetReal: parameter %s is fixed after initialisation", name);
        if (kind == QW_PARAM && !before_init && !tunable_now)
            return ERR(c, "fmi2SetReal: tunable parameter %s is set between steps or in event mode only", name);
        char why[200];
        if (value_problem(vr[i], value[i], why, sizeof why)) return ERR(c, "fmi2SetReal: %s", why);
        params |= kind == QW_PARAM;
    }
    if (params && !before_init) { /* tunables: the set must fit together before it is applied */
        double r[QW_N_REAL];
        char why[200];
        memcpy(r, c->r, sizeof r);
        for (size_t i = 0; i < n; i++) r[vr[i]] = value[i];
        if (params_problem(r, why, sizeof why)) return ERR(c, "fmi2SetReal: %s", why);
    }
    for (size_t i = 0; i < n; i++) c->r[vr[i]] = value[i];
    if (params && !before_init) load_params(c); /* derived parameters (C_T_prime, omega_hover) follow */
    c->dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                          const fmi2Integer value[]) {
    (void)vr; (void)value;
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2SetInteger", ST_INSTANTIATED | ST_INIT | ST_RUNNING)) return fmi2Error;
    return n ? ERR(c, "fmi2SetInteger: inflow_failures is an output") : fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                          const fmi2Boolean value[]) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2SetBoolean", ST_INSTANTIATED | ST_INIT)) return fmi2Error;
    if (n && (!vr || !value)) return ERR(c, "fmi2SetBoolean: NULL array");
    for (size_t i = 0; i < n; i++)
        if (vr[i] >= QW_N_BOOLEAN) return ERR(c, "fmi2SetBoolean: unknown value reference %u", vr[i]);
    for (size_t i = 0; i < n; i++) c->boolean[vr[i]] = value[i] ? 1 : 0;
    c->dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                         const fmi2String value[]) {
    (void)vr; (void)value;
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2SetString", ST_INSTANTIATED | ST_INIT | ST_RUNNING)) return fmi2Error;
    return n ? ERR(c, "fmi2SetString: the model has no string variables") : fmi2OK;
}

/* ---------------------------------------------------------------- FMU states
 * A snapshot holds everything a step reads or writes: the variable values (parameters, inputs,
 * states, outputs), the Booleans, the inflow-failure counter, the time and the mode; the derived
 * parameters are recomputed from them on restore (deterministically), so a restored instance
 * continues bit for bit. Serialised, it is this struct's bytes after a magic number and the
 * GUID: valid for the same binary (platform) and model only, which deserialising checks. */

#define QW_STATE_MAGIC 0x51575331u /* "QWS1" */

typedef struct {
    unsigned magic;
    char guid[64];
    State state;
    double r[QW_N_REAL];
    int boolean[QW_N_BOOLEAN];
    int inflow_failures;
    double time;
} Snapshot;

/* Tolerance on ||R^T R - I|| of a restored attitude state: Co-Simulation keeps R on SO(3) to ~1e-12,
 * Model Exchange at a loose solver tolerance (1e-5) to ~1e-5; a state beyond 1e-4 is not one the
 * model produced. */
#define QW_STATE_R_TOL 1e-4

/* Why the snapshot ``s`` (read from untrusted bytes) is not a state the model can be in, written to
 * why (returns 1), or 0 when it is: the mode one of the states, the Booleans 0 or 1, the inflow-failure
 * count >= 0, the time finite, every real finite and inside its declared range (value_fine, the
 * check of fmi2SetReal), R0 and R rotations. With dt_internal > 0 and max_substeps <= 1e12 in
 * range, a step's sub-step count cannot overflow (step_begin). */
static int snapshot_invalid(const Snapshot *s, char *why, size_t n) {
    const unsigned mode = (unsigned)s->state;
    if (mode == 0 || (mode & (mode - 1)) != 0 || mode > (unsigned)ST_ERROR)
        return snprintf(why, n, "mode %u is not a state of the model", mode), 1;
    for (int i = 0; i < QW_N_BOOLEAN; i++)
        if (s->boolean[i] != 0 && s->boolean[i] != 1)
            return snprintf(why, n, "%s = %d is not a Boolean", qw_boolean_name[i], s->boolean[i]), 1;
    if (s->inflow_failures < 0)
        return snprintf(why, n, "inflow_failures = %d is negative", s->inflow_failures), 1;
    if (!isfinite(s->time)) return snprintf(why, n, "time = %g is not finite", s->time), 1;
    for (int vr = 0; vr < QW_N_REAL; vr++)
        if (value_problem((fmi2ValueReference)vr, s->r[vr], why, n)) return 1;
    if (params_problem(s->r, why, n)) return 1;
    double det, e = rotation_error(s->r + VR_R0_11, &det);
    if (!(e < 1e-9) || !(det > 0.0))
        return snprintf(why, n, "R0_11..R0_33 is not a rotation (||R0^T R0 - I|| = %g, det = %g)", e, det), 1;
    e = rotation_error(s->r + VR_R_11, &det);
    if (!(e < QW_STATE_R_TOL) || !(det > 0.0))
        return snprintf(why, n, "R_11..R_33 is not a rotation (||R^T R - I|| = %g, det = %g)", e, det), 1;
    return 0;
}

static void snapshot_take(const Instance *c, Snapshot *s) {
    memset(s, 0, sizeof *s);
    s->magic = QW_STATE_MAGIC;
    strncpy(s->guid, QW_GUID, sizeof s->guid - 1);
    s->state = c->state;
    memcpy(s->r, c->r, sizeof s->r);
    memcpy(s->boolean, c->boolean, sizeof s->boolean);
    s->inflow_failures = c->inflow_failures;
    s->time = c->time;
}

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2GetFMUstate", ~0)) return fmi2Error;
    if (!state) return ERR(c, "fmi2GetFMUstate: NULL FMUstate pointer");
    Snapshot *s = (Snapshot *)*state;
    if (!s) s = malloc(sizeof *s); /* FMI 2.0: a non-NULL *FMUstate is overwritten in place */
    if (!s) return ERR(c, "fmi2GetFMUstate: out of memory");
    snapshot_take(c, s);
    *state = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2SetFMUstate", ~0)) return fmi2Error;
    const Snapshot *s = (const Snapshot *)state;
    if (!s || s->magic != QW_STATE_MAGIC) return ERR(c, "fmi2SetFMUstate: not an FMU state of this model");
    memcpy(c->r, s->r, sizeof c->r);
    memcpy(c->boolean, s->boolean, sizeof c->boolean);
    c->inflow_failures = s->inflow_failures;
    c->time = s->time;
    c->state = s->state;
    load_params(c);
    c->dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    Instance *c = (Instance *)comp;
    if (!c) return fmi2Error;
    if (!state) return ERR(c, "fmi2FreeFMUstate: NULL FMUstate pointer");
    free(*state);
    *state = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *n) {
    Instance *c = (Instance *)comp;
    if (!c) return fmi2Error;
    if (!state || !n) return ERR(c, "fmi2SerializedFMUstateSize: NULL pointer");
    *n = sizeof(Snapshot);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte b[], size_t n) {
    Instance *c = (Instance *)comp;
    if (!c) return fmi2Error;
    if (!state || !b) return ERR(c, "fmi2SerializeFMUstate: NULL pointer");
    if (n != sizeof(Snapshot)) return ERR(c, "fmi2SerializeFMUstate: size %zu, expected %zu", n, sizeof(Snapshot));
    memcpy(b, state, sizeof(Snapshot));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte b[], size_t n, fmi2FMUstate *state) {
    Instance *c = (Instance *)comp;
    if (!c) return fmi2Error;
    if (!b || !state) return ERR(c, "fmi2DeSerializeFMUstate: NULL pointer");
    Snapshot tmp;
    if (n != sizeof tmp) return ERR(c, "fmi2DeSerializeFMUstate: %zu bytes, expected %zu", n, sizeof tmp);
    memcpy(&tmp, b, sizeof tmp);
    if (tmp.magic != QW_STATE_MAGIC || strncmp(tmp.guid, QW_GUID, sizeof tmp.guid) != 0)
        return ERR(c, "fmi2DeSerializeFMUstate: not a serialised state of this model (magic or GUID)");
    char why[200];
    if (snapshot_invalid(&tmp, why, sizeof why))
        return ERR(c, "fmi2DeSerializeFMUstate: invalid state: %s", why);
    Snapshot *s = (Snapshot *)*state;
    if (!s) s = malloc(sizeof *s);
    if (!s) return ERR(c, "fmi2DeSerializeFMUstate: out of memory");
    *s = tmp;
    *state = s;
    return fmi2OK;
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz,
                                        const fmi2Real dv[], fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    return ERR((Instance *)c, "fmi2GetDirectionalDerivative: not supported");
}

/* ---------------------------------------------------------------- Model Exchange */

fmi2Status fmi2EnterEventMode(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2EnterEventMode", ST_EVENT | ST_CONT) || c->type != fmi2ModelExchange)
        return fmi2Error;
    c->state = ST_EVENT;
    return fmi2OK;
}

fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *info) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2NewDiscreteStates", ST_EVENT)) return fmi2Error;
    if (!info) return ERR(c, "fmi2NewDiscreteStates: NULL eventInfo");
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2EnterContinuousTimeMode", ST_EVENT)) return fmi2Error;
    c->state = ST_CONT;
    return fmi2OK;
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2CompletedIntegratorStep", ST_CONT)) return fmi2Error;
    if (!enterEventMode || !terminateSimulation) return ERR(c, "fmi2CompletedIntegratorStep: NULL pointer");
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2SetTime", ST_EVENT | ST_CONT)) return fmi2Error;
    if (!isfinite(time)) return ERR(c, "fmi2SetTime: time %g is not finite", time);
    c->time = time;
    return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2SetContinuousStates", ST_CONT)) return fmi2Error;
    if (nx != QW_NX) return ERR(c, "fmi2SetContinuousStates: nx = %zu, expected %d", nx, QW_NX);
    if (!x) return ERR(c, "fmi2SetContinuousStates: NULL array");
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(x[i]))
            return ERR(c, "fmi2SetContinuousStates: %s is not finite", qw_real_name[VR_x_1 + i]);
    memcpy(c->r + VR_x_1, x, nx * sizeof(double));
    c->dirty = 1;
    return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real dx[], size_t nx) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2GetDerivatives", ST_INIT | ST_RUNNING | ST_TERMINATED)) return fmi2Error;
    if (nx != QW_NX) return ERR(c, "fmi2GetDerivatives: nx = %zu, expected %d", nx, QW_NX);
    if (!dx) return ERR(c, "fmi2GetDerivatives: NULL array");
    update_outputs(c);
    memcpy(dx, c->r + VR_der_x_1, nx * sizeof(double));
    for (size_t i = 0; i < nx; i++)
        if (!isfinite(dx[i]))
            return ERR(c, "fmi2GetDerivatives: %s is not finite at t=%g", qw_real_name[VR_der_x_1 + i], c->time);
    return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real z[], size_t nz) {
    (void)z;
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2GetEventIndicators", ST_INIT | ST_RUNNING | ST_TERMINATED)) return fmi2Error;
    return nz ? ERR(c, "fmi2GetEventIndicators: the model has none") : fmi2OK;
}

fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2GetContinuousStates", ST_INIT | ST_RUNNING | ST_TERMINATED)) return fmi2Error;
    if (nx != QW_NX) return ERR(c, "fmi2GetContinuousStates: nx = %zu, expected %d", nx, QW_NX);
    if (!x) return ERR(c, "fmi2GetContinuousStates: NULL array");
    memcpy(x, c->r + VR_x_1, nx * sizeof(double));
    return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
    Instance *c = (Instance *)comp;
    if (!allowed(c, "fmi2GetNominalsOfContinuousStates", ~0)) return fmi2Error;
    if (nx != QW_NX) return ERR(c, "fmi2GetNominalsOfContinuousStates: nx = %zu, expected %d", nx, QW_NX);
    if (!x) return ERR(c, "fmi2GetNominalsOfContinuousStates: NULL array");
    for (size_t i = 0; i < nx; i++) x[i] = 1.0;
    return fmi2OK;
}

/* ---------------------------------------------------------------- Co-Simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    return ERR((Instance *)c, "fmi2SetRealInputDerivatives: not supported");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    return ERR((Instance *)c, "fmi2GetRealOutputDerivatives: not supported");
}

/* The checks of fmi2DoStep; on success *nsub is the number of internal steps (of h / *nsub). */
static fmi2Status step_begin(Instance *c, fmi2Real t, fmi2Real h, long *nsub) {
    if (!allowed(c, "fmi2DoStep", ST_STEP) || c->type != fmi2CoSimulation) return fmi2Error;
    if (!(h > 0.0) || !isfinite(h)) return ERR(c, "fmi2DoStep: communication step %g must be > 0", h);
    if (!(fabs(t - c->time) <= 1e-9 * fmax(1.0, fabs(c->time))))
        return ERR(c, "fmi2DoStep: communication point %.17g is not the FMU's time %.17g", t, c->time);
    /* sub-steps of equal length no larger than dt_internal, so the step ends exactly at t + h;
     * counted in double (no overflow) and bounded by max_substeps */
    const double dt = c->r[VR_dt_internal];
    double nd = ceil(h / dt * (1.0 - 1e-12));
    if (nd < 1.0) nd = 1.0;
    if (!(nd <= c->r[VR_max_substeps]) || !(nd <= 1e15)) /* 1e15 < LONG_MAX: the cast below is exact */
        return ERR(c, "fmi2DoStep: a step of %g s needs %.3g internal steps of dt_internal = %g s, more than "
                   "max_substeps = %.3g (shorten the step, or raise dt_internal or max_substeps)", h, nd, dt,
                   c->r[VR_max_substeps]);
    *nsub = (long)nd;
    return fmi2OK;
}

/* After the internal steps: the new time, and an error if a state is not finite. */
static fmi2Status step_end(Instance *c, fmi2Real t, fmi2Real h) {
    const double *st = c->r + VR_x_1;
    c->time = t + h;
    c->dirty = 1;
    for (int i = 0; i < QW_NX; i++)
        if (!isfinite(st[i])) {
            c->state = ST_ERROR;
            return ERR(c, "fmi2DoStep: state %s is not finite at t=%g", qw_real_name[VR_x_1 + i],
                       c->time);
        }
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    (void)noSetPrior;
    Instance *c = (Instance *)comp;
    long n;
    if (step_begin(c, t, h, &n) != fmi2OK) return fmi2Error;
    const double sub = h / (double)n;
    double *st = c->r + VR_x_1;
    for (long k = 0; k < n; k++) qw_step(&c->p, st, c->r + VR_omega_1, sub);
    if (step_end(c, t, h) != fmi2OK) return fmi2Error;
    update_outputs(c);
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    return ERR((Instance *)c, "fmi2CancelStep: not supported (doStep is synchronous)");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) {
    (void)s; (void)v;
    if (!c) return fmi2Error;
    return ERR((Instance *)c, "fmi2GetStatus: not supported (doStep is synchronous)");
}
fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *v) {
    Instance *c = (Instance *)comp;
    if (!c) return fmi2Error;
    if (!v) return ERR(c, "fmi2GetRealStatus: NULL value pointer");
    if (s == fmi2LastSuccessfulTime) {
        *v = c->time;
        return fmi2OK;
    }
    return ERR(c, "fmi2GetRealStatus: only fmi2LastSuccessfulTime is supported");
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) {
    (void)s; (void)v;
    return ERR((Instance *)c, "fmi2GetIntegerStatus: not supported");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) {
    (void)s; (void)v;
    return ERR((Instance *)c, "fmi2GetBooleanStatus: not supported");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) {
    (void)s; (void)v;
    return ERR((Instance *)c, "fmi2GetStringStatus: not supported");
}

/* ---------------------------------------------------------------- batch extension (not FMI) */

static int batch_lanes = 1; /* qw_batch_config */

/* Whether the lane kernel (fmu/src/lanes.c) steps the batches (lanes 1) or fmi2DoStep every
 * instance (0, the reference the kernel is tested against); -1 only asks. Returns the previous
 * setting. */
int qw_batch_config(int lanes) {
    const int was = batch_lanes;
    if (lanes >= 0) batch_lanes = lanes != 0;
    return was;
}

/* The instruction set the lane kernel runs with on this CPU (target_clones picks the same). */
const char *qw_batch_isa(void) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(QW_NO_CLONES)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return "avx512f";
    if (__builtin_cpu_supports("avx2")) return "avx2";
#endif
    return "baseline";
}

static int same_params(const qw_params *a, const qw_params *b) {
    return memcmp(a, b, sizeof *a) == 0; /* instances are calloc'd, params loaded field by field */
}

/* Steps the k <= QW_LANES instances g[] (same parameters, n internal steps each) with the lane
 * kernel and writes each one's status into status[idx[]]; with outputs set, also evaluates the model
 * at the new states on the lanes (the derivatives and diagnostics a read asks for: update_outputs's
 * values, bit for bit, without its scalar call per instance). */
static void step_group(Instance **g, const size_t *idx, int k, long n, double t, double h, int *status,
                       int outputs) {
    double st[QW_NX][QW_LANES], in[QW_NU][QW_LANES];
    for (int l = 0; l < QW_LANES; l++) { /* unused lanes repeat the first vehicle */
        const Instance *c = g[l < k ? l : 0];
        for (int i = 0; i < QW_NX; i++) st[i][l] = c->r[VR_x_1 + i];
        for (int i = 0; i < QW_NU; i++) in[i][l] = c->r[VR_omega_1 + i];
    }
    const double sub = h / (double)n;
    for (long s = 0; s < n; s++) qw_step_lanes(&g[0]->p, st, in, sub);
    double dst[QW_NX][QW_LANES];
    qw_diag d[QW_LANES];
    if (outputs) qw_derivatives_lanes(&g[0]->p, st, in, dst, d);
    for (int l = 0; l < k; l++) {
        for (int i = 0; i < QW_NX; i++) g[l]->r[VR_x_1 + i] = st[i][l];
        const int e = step_end(g[l], t, h);
        if (e > status[idx[l]]) status[idx[l]] = e;
        if (outputs && e == fmi2OK) {
            for (int i = 0; i < QW_NX; i++) g[l]->r[VR_der_x_1 + i] = dst[i][l];
            store_outputs(g[l], &d[l]);
        }
    }
}

/* Steps n Co-Simulation instances of this model in one call: for each instance, set the QW_NU
 * inputs (omega_1..4, vw_1..3, dvw_11..43) from inputs[QW_NU i..], do one step of h from t, and read nout Reals
 * into outputs[stride i..] (reading states only skips the diagnostics evaluation). Used by
 * quadnn.plant.BatchPlant to fly many vehicles with one foreign call per control step; any FMI
 * importer can ignore it. Consecutive instances with the same parameters are stepped QW_LANES
 * at a time by the lane kernel (bit for bit fmi2DoStep; the diagnostics are evaluated when read,
 * not after every step); status[i] receives each instance's worst fmi2Status; the return value
 * is the worst over all. */
/* Whether fmi2SetReal would accept the QW_NU inputs u of c in one call without logging it (a stepping
 * Co-Simulation instance, every value_fine); the batch step then stores them itself and leaves
 * every other case, with its message, to fmi2SetReal. */
static int inputs_fine(const Instance *c, const fmi2ValueReference *vr, const double *u) {
    if (!c || !u || c->state != ST_STEP || c->log_calls) return 0;
    int ok = 1;
    for (int i = 0; i < QW_NU; i++) ok &= value_fine(vr[i], u[i]);
    return ok;
}

/* outputs[0 .. nout) = c's values at vr[] as fmi2GetReal would give them, when that needs no model
 * evaluation (plain is set: no derivative or diagnostic among vr, every reference known) and no
 * logging, and every value is finite; 0 (nothing promised) otherwise: fmi2GetReal then reads them. */
static int read_plain(const Instance *c, int plain, const fmi2ValueReference *vr, size_t nout, double *outputs) {
    if (!plain || !c || !(c->state & ST_RUNNING) || c->log_calls) return 0;
    int ok = 1;
    for (size_t i = 0; i < nout; i++) {
        outputs[i] = c->r[vr[i]];
        ok &= isfinite(outputs[i]);
    }
    return ok;
}

int qw_batch_step(fmi2Component *comps, size_t n, const double *inputs, double t, double h,
                  const fmi2ValueReference *vr_out, size_t nout, double *outputs, size_t stride,
                  int *status) {
    /* the inputs are consecutive value references, in the order of qw_step's in[] */
    _Static_assert(VR_dvw_43 == VR_omega_1 + QW_NU - 1, "inputs out of order");
    fmi2ValueReference vr_in[QW_NU];
    for (int j = 0; j < QW_NU; j++) vr_in[j] = VR_omega_1 + j;
    Instance *g[QW_LANES];
    size_t idx[QW_LANES];
    int k = 0;
    long gn = 0;
    /* plain: every output a stored value (read_plain); derived: a derivative or diagnostic among
     * them, evaluated on the lanes after the step (step_group) */
    int plain = nout == 0 || (vr_out && outputs), derived = 0;
    for (size_t i = 0; vr_out && outputs && i < nout; i++) {
        const int d = vr_out[i] >= VR_der_x_1 && vr_out[i] <= VR_inflow_residual;
        derived |= d;
        plain &= vr_out[i] < QW_N_REAL && !d;
    }
    for (size_t i = 0; i < n; i++) {
        Instance *c = (Instance *)comps[i];
        const double *u = inputs ? inputs + QW_NU * i : NULL;
        int s;
        if (inputs_fine(c, vr_in, u)) { /* what fmi2SetReal stores for these, without its lookups */
            for (int j = 0; j < QW_NU; j++) c->r[vr_in[j]] = u[j];
            c->dirty = 1;
            s = fmi2OK;
        } else {
            s = fmi2SetReal(comps[i], vr_in, QW_NU, u);
        }
        status[i] = s;
        if (s > fmi2Warning) continue;
        if (!batch_lanes) {
            int d = fmi2DoStep(comps[i], t, h, fmi2True);
            if (d > s) status[i] = d;
            continue;
        }
        long nsub;
        if (step_begin(c, t, h, &nsub) != fmi2OK) {
            status[i] = fmi2Error;
            continue;
        }
        if (k && (nsub != gn || !same_params(&c->p, &g[0]->p))) { /* a new group */
            step_group(g, idx, k, gn, t, h, status, derived);
            k = 0;
        }
        g[k] = c, idx[k] = i, gn = nsub;
        if (++k == QW_LANES) {
            step_group(g, idx, k, gn, t, h, status, derived);
            k = 0;
        }
    }
    if (k) step_group(g, idx, k, gn, t, h, status, derived);
    int worst = fmi2OK;
    for (size_t i = 0; i < n; i++) {
        int s = status[i];
        int r = read_plain((Instance *)comps[i], plain, vr_out, nout, outputs + stride * i)
                    ? fmi2OK
                    : fmi2GetReal(comps[i], vr_out, nout, outputs + stride * i);
        if (r > s) s = r;
        status[i] = s;
        if (s > worst) worst = s;
    }
    return worst;
}
