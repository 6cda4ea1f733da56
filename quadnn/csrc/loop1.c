/* The closed loop of one vehicle on the compiled backend, in C (quadnn/native_loop.py).

   One call flies a window of control periods exactly as quadnn.simulation.Flight.step does, in
   the same order and with the same floating-point operations, without the ~50 Python-level
   numpy and torch calls a period otherwise costs:

     1. the reference and the wind of period k (precomputed by the caller for the window);
     2. the control period: the AOTInductor artifact's container, run on tensor handles over the
        caller's buffers (plant outputs, reference, parameters, controller state);
     3. the divergence monitor's fast test (DivergenceMonitor.all_fine); if it fails, the period
        is handed back untouched (the controller state is committed only after it passes) and
        the caller's Python step runs it, with its detailed checks;
     4. the log row (Recorder.record) and the metrics row (OnlineMetrics.add);
     5. the plant: rotor speeds and wind into the inputs, the FMU binary's qw_batch_step.

   Only C and the AOTI/shim C ABI are used: the artifact's functions are looked up in its shared
   library, the tensor-handle functions in libtorch_cpu (both already loaded by torch). */

#include <dlfcn.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *Handle; /* AtenTensorHandle */
typedef void *Container;
typedef int32_t (*create_fn)(Container *, size_t, const char *, const char *);
typedef int32_t (*delete_fn)(Container);
typedef int32_t (*run_fn)(Container, Handle *, size_t, Handle *, size_t, void *, void *);
typedef int32_t (*last_error_fn)(const char **);
typedef int32_t (*from_blob_fn)(void *, int64_t, const int64_t *, const int64_t *, int64_t, int32_t, int32_t,
                                int32_t, Handle *);
typedef int32_t (*new_handle_fn)(Handle, Handle *);
typedef int32_t (*data_ptr_fn)(Handle, void **);
typedef int32_t (*numel_fn)(Handle, int64_t *);
typedef int32_t (*dim_fn)(Handle, int64_t *);
typedef int32_t (*shape_fn)(Handle, int64_t **);
typedef int32_t (*del_tensor_fn)(Handle);
typedef int32_t (*code_fn)(void);
typedef int (*batch_step_fn)(void **, size_t, const double *, double, double, const unsigned *, size_t, double *,
                             size_t, int *);

#define QN_MAX_IO 512
#define QN_MAX_DIM 8

typedef struct {
    void *model_lib, *torch_lib;
    Container container;
    delete_fn del;
    run_fn run;
    last_error_fn last_error;
    new_handle_fn new_handle;
    data_ptr_fn data_ptr;
    numel_fn numel;
    dim_fn dim;
    shape_fn strides;
    shape_fn sizes;
    del_tensor_fn del_tensor;
    size_t n_in, n_out;
    Handle in[QN_MAX_IO];      /* persistent handles over the caller's input buffers */
    double *dst[QN_MAX_IO];    /* where output i is copied (omega, block, then the state) */
    int64_t count[QN_MAX_IO];  /* and how many doubles it holds */
    Handle out[QN_MAX_IO];     /* the last run's outputs, until released */
    int holding;
    char error[600];
} qn_model;

/* One window of periods; the field order is mirrored by native_loop._Window (ctypes). */
typedef struct {
    int64_t k0, n;        /* periods k0 .. k0 + n - 1 */
    double dt;            /* s */
    const double *wind;   /* (n, 3) m/s */
    const double *xd;     /* (n, 15): the reference jet, (5, 3) row-major */
    const double *b1d;    /* (n, 9) */
    double *xd_in, *b1d_in; /* the model's reference inputs (15, 9) */
    double *omega, *block;  /* the model's outputs as copied: (4,), (n_col,) */
    int64_t n_col;
    double *out;          /* plant outputs (n_outputs,), the states first; also the model's y */
    int64_t n_outputs, n_states, r33, deltas, n_deltas;
    batch_step_fn step;
    void **comps;
    double *inputs;       /* plant inputs (one row) */
    int64_t omega_in, vw_in;
    const unsigned *vr;
    int64_t n_vr;
    int *status;
    double time;          /* the plant's time, advanced by dt per period */
    double limit;         /* m, max_position_error */
    int64_t ex_norm, eR_norm, saturated; /* block columns */
    double *log;          /* (n_log, n_log_cols) or NULL */
    int64_t log_every, n_log_cols, log_t, log_state, log_ref, log_block, n_block, log_vw, log_deltas;
    double *h;            /* the metrics history (chunk, 4), row j next */
    int64_t j;
    int64_t done, why;    /* periods completed; 0 all, 1 monitor (period k0+done not flown), 2 plant
                             failed in period k0+done (everything but the plant done), -1 error */
    double t_ctrl, t_log, t_plant; /* s */
} qn_window;

static void fail(char *err, size_t n, const char *what, const char *detail) {
    snprintf(err, n, "%s%s%s", what, detail ? ": " : "", detail ? detail : "");
}

static void *sym(void *lib, const char *name, char *err, size_t n) {
    void *p = dlsym(lib, name);
    if (!p) fail(err, n, "symbol not found", name);
    return p;
}

static void release(qn_model *m) {
    if (!m->holding) return;
    for (size_t i = 0; i < m->n_out; i++) m->del_tensor(m->out[i]);
    m->holding = 0;
}

void qn_model_close(qn_model *m) {
    if (!m) return;
    release(m);
    for (size_t i = 0; i < m->n_in; i++)
        if (m->in[i]) m->del_tensor(m->in[i]);
    if (m->container) m->del(m->container);
    if (m->model_lib) dlclose(m->model_lib);
    if (m->torch_lib) dlclose(m->torch_lib);
    free(m);
}

/* Open the artifact's library and bind its inputs: input i is a float64 tensor at in_data[i]
   with in_ndim[i] dimensions, sizes and strides (elements) in rows i of in_sizes/in_strides
   (QN_MAX_DIM each); output i is copied to out_dst[i], out_numel[i] doubles. */
qn_model *qn_model_open(const char *model_so, const char *torch_so, int64_t n_in, double **in_data,
                        const int64_t *in_ndim, const int64_t *in_sizes, const int64_t *in_strides, int64_t n_out,
                        double **out_dst, const int64_t *out_numel, char *err, int64_t err_len) {
    size_t en = (size_t)err_len;
    if (n_in > QN_MAX_IO || n_out > QN_MAX_IO) {
        fail(err, en, "too many inputs or outputs for the native loop", NULL);
        return NULL;
    }
    qn_model *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->torch_lib = dlopen(torch_so, RTLD_NOW | RTLD_NOLOAD);
    if (!m->torch_lib) m->torch_lib = dlopen(torch_so, RTLD_NOW);
    m->model_lib = m->torch_lib ? dlopen(model_so, RTLD_NOW | RTLD_LOCAL) : NULL;
    if (!m->model_lib) {
        fail(err, en, "dlopen", dlerror());
        qn_model_close(m);
        return NULL;
    }
    create_fn create = (create_fn)sym(m->model_lib, "AOTInductorModelContainerCreateWithDevice", err, en);
    m->del = (delete_fn)sym(m->model_lib, "AOTInductorModelContainerDelete", err, en);
    m->run = (run_fn)sym(m->model_lib, "AOTInductorModelContainerRun", err, en);
    m->last_error = (last_error_fn)dlsym(m->model_lib, "AOTInductorGetLastError");
    from_blob_fn from_blob = (from_blob_fn)sym(m->torch_lib, "aoti_torch_create_tensor_from_blob", err, en);
    m->new_handle = (new_handle_fn)sym(m->torch_lib, "aoti_torch_new_tensor_handle", err, en);
    m->data_ptr = (data_ptr_fn)sym(m->torch_lib, "aoti_torch_get_data_ptr", err, en);
    m->numel = (numel_fn)sym(m->torch_lib, "aoti_torch_get_numel", err, en);
    m->dim = (dim_fn)sym(m->torch_lib, "aoti_torch_get_dim", err, en);
    m->sizes = (shape_fn)sym(m->torch_lib, "aoti_torch_get_sizes", err, en);
    m->strides = (shape_fn)sym(m->torch_lib, "aoti_torch_get_strides", err, en);
    m->del_tensor = (del_tensor_fn)sym(m->torch_lib, "aoti_torch_delete_tensor_object", err, en);
    code_fn f64 = (code_fn)sym(m->torch_lib, "aoti_torch_dtype_float64", err, en);
    code_fn cpu = (code_fn)sym(m->torch_lib, "aoti_torch_device_type_cpu", err, en);
    if (!(create && m->del && m->run && from_blob && m->new_handle && m->data_ptr && m->numel && m->dim &&
          m->sizes && m->strides && m->del_tensor && f64 && cpu)) {
        qn_model_close(m);
        return NULL;
    }
    if (create(&m->container, 1, "cpu", NULL)) {
        m->container = NULL;
        fail(err, en, "creating the artifact's model container failed", NULL);
        qn_model_close(m);
        return NULL;
    }
    m->n_in = (size_t)n_in;
    for (size_t i = 0; i < m->n_in; i++) {
        if (from_blob(in_data[i], in_ndim[i], in_sizes + QN_MAX_DIM * i, in_strides + QN_MAX_DIM * i, 0, f64(),
                      cpu(), 0, &m->in[i])) {
            m->in[i] = NULL;
            fail(err, en, "creating an input tensor handle failed", NULL);
            qn_model_close(m);
            return NULL;
        }
    }
    m->n_out = (size_t)n_out;
    for (size_t i = 0; i < m->n_out; i++) {
        m->dst[i] = out_dst[i];
        m->count[i] = out_numel[i];
    }
    return m;
}

const char *qn_model_error(const qn_model *m) { return m->error; }

/* Whether the tensor is dense row-major (dimensions of size 1 have any stride). */
static int dense(qn_model *m, Handle t) {
    int64_t nd, *sz, *st, expect = 1;
    if (m->dim(t, &nd) || m->sizes(t, &sz) || m->strides(t, &st)) return 0;
    for (int64_t d = nd - 1; d >= 0; d--) {
        if (sz[d] != 1 && st[d] != expect) return 0;
        expect *= sz[d];
    }
    return 1;
}

/* Run the artifact once on the bound inputs; the outputs are held until release(). With
   check set, every output must be dense with the announced number of doubles. */
static int model_run(qn_model *m, int check) {
    Handle in[QN_MAX_IO];
    for (size_t i = 0; i < m->n_in; i++) {
        if (m->new_handle(m->in[i], &in[i])) {
            for (size_t j = 0; j < i; j++) m->del_tensor(in[j]);
            fail(m->error, sizeof m->error, "aoti_torch_new_tensor_handle failed", NULL);
            return -1;
        }
    }
    if (m->run(m->container, in, m->n_in, m->out, m->n_out, NULL, NULL)) { /* (inputs stolen) */
        const char *msg = NULL;
        if (m->last_error) m->last_error(&msg);
        fail(m->error, sizeof m->error, "the control period's artifact failed", msg);
        return -1;
    }
    m->holding = 1;
    if (check) {
        for (size_t i = 0; i < m->n_out; i++) {
            int64_t n = -1;
            m->numel(m->out[i], &n);
            if (n != m->count[i] || !dense(m, m->out[i])) {
                snprintf(m->error, sizeof m->error, "output %zu: %lld doubles or not dense, expected %lld", i,
                         (long long)n, (long long)m->count[i]);
                release(m);
                return -1;
            }
        }
    }
    return 0;
}

static void copy_out(qn_model *m, size_t i) {
    void *p = NULL;
    m->data_ptr(m->out[i], &p);
    memmove(m->dst[i], p, (size_t)m->count[i] * sizeof(double));
}

/* One checked run whose outputs are copied but whose state is not committed (a dry run). */
int qn_model_check(qn_model *m) {
    if (model_run(m, 1)) return -1;
    release(m);
    return 0;
}

static int finite(const double *a, int64_t n) {
    for (int64_t i = 0; i < n; i++)
        if (!isfinite(a[i])) return 0;
    return 1;
}

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int64_t qn_fly(qn_model *m, qn_window *w) {
    w->done = 0;
    w->why = 0;
    for (int64_t i = 0; i < w->n; i++) {
        const int64_t k = w->k0 + i;
        const double t = (double)k * w->dt;
        const double *vw = w->wind + 3 * i, *xd = w->xd + 15 * i;
        const double c0 = now();
        memcpy(w->xd_in, xd, 15 * sizeof(double));
        memcpy(w->b1d_in, w->b1d + 9 * i, 9 * sizeof(double));
        if (model_run(m, 0)) {
            w->why = -1;
            return -1;
        }
        copy_out(m, 0);
        copy_out(m, 1);
        const double c1 = now();
        w->t_ctrl += c1 - c0;
        const double *b = w->block;
        /* DivergenceMonitor.all_fine: a NaN fails both comparisons */
        const int fine = b[w->ex_norm] <= w->limit && w->out[w->r33] >= 0 && finite(w->out, w->n_states) &&
                         finite(vw, 3) && finite(xd, 15) && finite(b, w->n_col);
        if (!fine) {
            release(m);
            w->why = 1;
            return 1;
        }
        for (size_t o = 2; o < m->n_out; o++) copy_out(m, o); /* the controller state, committed */
        release(m);
        if (w->log && k % w->log_every == 0) { /* Recorder.record */
            double *row = w->log + (k / w->log_every) * w->n_log_cols;
            row[w->log_t] = t;
            memcpy(row + w->log_state, w->out, (size_t)w->n_states * sizeof(double));
            memcpy(row + w->log_ref, xd, 6 * sizeof(double)); /* x_d and v_d: the jet's rows 0, 1 */
            memcpy(row + w->log_block, b, (size_t)w->n_block * sizeof(double));
            memcpy(row + w->log_vw, vw, 3 * sizeof(double));
            memcpy(row + w->log_deltas, w->out + w->deltas, (size_t)w->n_deltas * sizeof(double));
        }
        double *hr = w->h + 4 * w->j; /* OnlineMetrics.add: |e_x|, |e_R|, saturated, alive */
        hr[0] = b[w->ex_norm];
        hr[1] = b[w->eR_norm];
        hr[2] = b[w->saturated];
        hr[3] = 1.0;
        w->j += 1;
        const double c2 = now();
        w->t_log += c2 - c1;
        memcpy(w->inputs + w->omega_in, w->omega, 4 * sizeof(double));
        memcpy(w->inputs + w->vw_in, vw, 3 * sizeof(double));
        w->status[0] = 0;
        const int worst = w->step(w->comps, 1, w->inputs, w->time, w->dt, w->vr, (size_t)w->n_vr, w->out,
                                  (size_t)w->n_outputs, w->status);
        w->time += w->dt;
        w->t_plant += now() - c2;
        if (worst > 1) {
            w->why = 2;
            return 2;
        }
        w->done = i + 1;
    }
    return 0;
}
