/* The closed loop on the compiled backend, in C (quadnn/compiled/native_loop.py).

   One call flies a window of control periods exactly as quadnn.simulation.Flight.step does, in
   the same order and with the same floating-point operations, without the ~50 Python-level
   numpy and torch calls a period otherwise costs:

     1. the reference and the wind of period k (precomputed by the caller for the window);
     2. per chunk of vehicles (quadnn.period.chunk_slices; one chunk of one vehicle is the common
        case), while its outputs are in the cache: its plant states and the reference staged in
        the artifact's layout (batch-first or batch-last), the control period run through the
        AOTInductor artifact's model container on tensor handles over those buffers, the
        parameters and the chunk's controller state; the divergence monitor's fast test
        (DivergenceMonitor.all_fine); the log rows (Recorder.record) and the metrics row
        (OnlineMetrics.add); the rotor speeds and wind into the plant's inputs;
     3. if the fast test failed for any vehicle, the period is handed back unflown (the controller
        state is committed only after every chunk passed) and the caller's Python step flies
        it, with its detailed checks; otherwise the state is committed;
     4. the plant: the FMU binary's qw_batch_step on every vehicle.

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
typedef int (*state_fn)(void *, void **);
typedef int (*field_fn)(int64_t, int64_t, int64_t);
typedef int (*batch_step_fn)(void **, size_t, const double *, double, double, const unsigned *, size_t, double *,
                             size_t, int *);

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
    size_t n_chunks, n_in, n_out;
    Handle *in;       /* [chunk][n_in] persistent handles over the caller's input buffers */
    double **src;     /* [chunk][n_in] their data */
    double **dst;     /* [chunk][n_out] where output o is copied (omega, block, then the state) */
    int64_t *count;   /* [chunk][n_out] and how many doubles it holds */
    Handle *out;      /* [chunk][n_out] the last runs' outputs, until released */
    size_t holding;   /* chunks whose outputs are held */
    /* the window's start, for flying chunk by chunk: the controller state, FMU states, outputs */
    double **state0;  /* [chunk][n_out - 2] */
    void **fmu0;      /* [B] */
    void **fmu_comps; /* (which instances fmu0 belongs to, and how they are freed) */
    state_fn free_state;
    double *out0;
    size_t n_fmu;
    char error[600];
} qn_model;

/* One window of periods; the field order is mirrored by native_loop._Window (ctypes). The
   vehicles are n_chunks consecutive chunks (start, size), one artifact call each; the model's
   inputs 0, 1, 2 (y, xd, b1d) and outputs 0, 1 (omega, block) of a chunk are staged here,
   batch-last ((r, size): the artifact's quadnn.compiled.batchlast layout) or batch-first ((size, r)). */
typedef struct {
    int64_t k0, n;        /* periods k0 .. k0 + n - 1 */
    double dt;            /* s */
    int64_t B, batch_last;
    const int64_t *start, *size; /* per chunk */
    const double *wind;   /* (n, B, 3) m/s */
    const double *xd;     /* (n, 15): the reference jet, (5, 3) row-major, shared by the vehicles */
    const double *b1d;    /* (n, 9) */
    int64_t n_col;        /* of the block */
    double *out;          /* plant outputs (B, n_outputs), the states first */
    int64_t n_outputs, n_states;
    batch_step_fn step;
    void **comps;
    double *inputs;       /* plant inputs (B, n_inputs) */
    int64_t n_inputs, omega_in, vw_in;
    const unsigned *vr;
    int64_t n_vr;
    int *status;
    double time;          /* the plant's time, advanced by dt per period */
    /* the envelope (quadnn.monitor.DivergenceMonitor.plan): limit i reads column lim_at[2 i + 1] of
       the plant outputs (lim_at[2 i] = 0) or of the block (1), which must lie in [lim[2 i], lim[2 i + 1]] */
    const int64_t *lim_at;
    const double *lim;
    int64_t n_lim;
    double *log;          /* (n_log, B, n_log_cols) or NULL */
    int64_t log_every, n_log_cols;
    /* the log row's plan (quadnn.recorder.Recorder.plan): rows (source, first source column, first
       log column, columns), sources 0 t, 1 the plant outputs, 2 the reference jet, 3 the block, 4 the wind */
    const int64_t *plan;
    int64_t n_plan;
    double *h;            /* the metrics history (chunk, n_h, B), row j next (quadnn.recorder.OnlineMetrics) */
    const int64_t *h_cols; /* the block columns of its first n_h - 1 rows; the last is alive (1) */
    int64_t n_h, j;
    int64_t done, why;    /* periods completed; 0 all, 1 monitor (period k0+done not flown), 2 plant
                             failed in period k0+done (everything but the plant done), -1 error */
    double t_ctrl, t_log, t_plant; /* s */
    /* chunk by chunk through the window (more than one chunk): the FMU's state functions, to
       go back to the window's start when a period there is not the common case; NULL: never */
    state_fn get_state, set_state, free_state;
    /* sensing (quadnn.sensing; n_rates = n_noise = 0 in the ideal world): the model's y is the
       states, then n_rates outputs from column `rates` (der(v), der(Omega)), then the period's
       sensor noise row of vehicle b, noise[(i B + b) n_noise ..] */
    int64_t rates, n_rates;
    const double *noise; /* (n, B, n_noise) */
    int64_t n_noise;
    /* a wind field over the airframe (quadnn.wind.field; NULL: none): for vehicles s0 .. s0 + n - 1
       at period k, their airframe points (centre, then the hubs x + R r_j, r_j = hubs (4, 3) body)
       go into field_pts (B, 5, 3), and field(k, s0, n) writes the field there into field_w
       (B, 5, 3); the centre's is added to the window's wind (vw_total (B, 3)), the hubs' offsets
       from it go into the plant inputs from column dvw_in; nonzero: the callback failed */
    field_fn field;
    const double *hubs;
    double *field_pts, *field_w, *vw_total;
    int64_t dvw_in;
    /* a compute delay that ends inside the period (quadnn.sensing: split s > 0): omega is (8,) per
       vehicle, the rotors get its first four for split s, then its last four for dt - split */
    double split;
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
    for (size_t c = 0; c < m->holding; c++)
        for (size_t o = 0; o < m->n_out; o++) {
            Handle *h = &m->out[c * m->n_out + o];
            if (*h) m->del_tensor(*h);
            *h = NULL;
        }
    m->holding = 0;
}

void qn_model_close(qn_model *m) {
    if (!m) return;
    if (m->out) release(m);
    if (m->state0)
        for (size_t i = 0; i < m->n_chunks * (m->n_out - 2); i++) free(m->state0[i]);
    if (m->fmu0)
        for (size_t b = 0; b < m->n_fmu; b++)
            if (m->fmu0[b]) m->free_state(m->fmu_comps[b], &m->fmu0[b]);
    free(m->state0);
    free(m->fmu0);
    free(m->out0);
    if (m->in)
        for (size_t i = 0; i < m->n_chunks * m->n_in; i++)
            if (m->in[i]) m->del_tensor(m->in[i]);
    if (m->container) m->del(m->container);
    if (m->model_lib) dlclose(m->model_lib);
    if (m->torch_lib) dlclose(m->torch_lib);
    free(m->in);
    free(m->src);
    free(m->dst);
    free(m->count);
    free(m->out);
    free(m);
}

/* Open the artifact's library and bind its inputs, chunk by chunk: input i of chunk c is a
   float64 tensor at in_data[c n_in + i] with in_ndim[.] dimensions, sizes and strides (elements)
   in rows c n_in + i of in_sizes/in_strides (QN_MAX_DIM each); output o of chunk c is copied to
   out_dst[c n_out + o], out_numel[.] doubles. */
qn_model *qn_model_open(const char *model_so, const char *torch_so, int64_t n_chunks, int64_t n_in, double **in_data,
                        const int64_t *in_ndim, const int64_t *in_sizes, const int64_t *in_strides, int64_t n_out,
                        double **out_dst, const int64_t *out_numel, char *err, int64_t err_len) {
    size_t en = (size_t)err_len, ni = (size_t)(n_chunks * n_in), no = (size_t)(n_chunks * n_out);
    qn_model *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->in = calloc(ni, sizeof *m->in);
    m->src = calloc(ni, sizeof *m->src);
    m->dst = calloc(no, sizeof *m->dst);
    m->count = calloc(no, sizeof *m->count);
    m->out = calloc(no, sizeof *m->out);
    if (!(m->in && m->src && m->dst && m->count && m->out)) {
        fail(err, en, "out of memory", NULL);
        qn_model_close(m);
        return NULL;
    }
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
    m->n_chunks = (size_t)n_chunks;
    m->n_in = (size_t)n_in;
    m->n_out = (size_t)n_out;
    for (size_t i = 0; i < ni; i++) {
        m->src[i] = in_data[i];
        if (from_blob(in_data[i], in_ndim[i], in_sizes + QN_MAX_DIM * i, in_strides + QN_MAX_DIM * i, 0, f64(),
                      cpu(), 0, &m->in[i])) {
            m->in[i] = NULL;
            fail(err, en, "creating an input tensor handle failed", NULL);
            qn_model_close(m);
            return NULL;
        }
    }
    for (size_t o = 0; o < no; o++) {
        m->dst[o] = out_dst[o];
        m->count[o] = out_numel[o];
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

/* Run chunk c of the artifact on its bound inputs; its outputs are held until release() (chunks
   are run in order). With check set, every output must be dense with the announced count. */
static int model_run(qn_model *m, size_t c, int check) {
    Handle in[m->n_in];
    Handle *bound = m->in + c * m->n_in, *out = m->out + c * m->n_out;
    for (size_t i = 0; i < m->n_in; i++) {
        if (m->new_handle(bound[i], &in[i])) {
            for (size_t j = 0; j < i; j++) m->del_tensor(in[j]);
            fail(m->error, sizeof m->error, "aoti_torch_new_tensor_handle failed", NULL);
            return -1;
        }
    }
    if (m->run(m->container, in, m->n_in, out, m->n_out, NULL, NULL)) { /* (inputs stolen) */
        const char *msg = NULL;
        if (m->last_error) m->last_error(&msg);
        fail(m->error, sizeof m->error, "the control period's artifact failed", msg);
        return -1;
    }
    m->holding = c + 1;
    if (check) {
        for (size_t o = 0; o < m->n_out; o++) {
            int64_t n = -1;
            m->numel(out[o], &n);
            if (n != m->count[c * m->n_out + o] || !dense(m, out[o])) {
                snprintf(m->error, sizeof m->error, "output %zu: %lld doubles or not dense, expected %lld", o,
                         (long long)n, (long long)m->count[c * m->n_out + o]);
                return -1;
            }
        }
    }
    return 0;
}

/* Output o of chunk c copied to its destination, its handle freed. */
static void take_out(qn_model *m, size_t c, size_t o) {
    void *p = NULL;
    size_t i = c * m->n_out + o;
    m->data_ptr(m->out[i], &p);
    memmove(m->dst[i], p, (size_t)m->count[i] * sizeof(double));
    m->del_tensor(m->out[i]);
    m->out[i] = NULL;
}

/* One checked run of every chunk, nothing committed (a dry run). */
int qn_model_check(qn_model *m) {
    for (size_t c = 0; c < m->n_chunks; c++) {
        if (model_run(m, c, 1)) {
            release(m);
            return -1;
        }
    }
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

/* Element (r, vehicle b of its chunk) of a staged chunk array of r_n rows. */
static inline size_t at(const qn_window *w, int64_t size, int64_t r, int64_t r_n, int64_t b) {
    return (size_t)(w->batch_last ? r * size + b : b * r_n + r);
}

/* The model's y, xd, b1d of chunk c in period i of the window from the plant outputs, the sensor
   noise and the shared reference. */
static void stage_inputs(qn_model *m, const qn_window *w, size_t c, int64_t i, const double *xd, const double *b1d) {
    const int64_t s0 = w->start[c], sz = w->size[c];
    const int64_t ns = w->n_states, nr = w->n_rates, ny = ns + nr + w->n_noise;
    double *y = m->src[c * m->n_in], *x = m->src[c * m->n_in + 1], *b = m->src[c * m->n_in + 2];
    for (int64_t v = 0; v < sz; v++) {
        const double *o = w->out + (s0 + v) * w->n_outputs;
        const double *z = w->n_noise ? w->noise + (i * w->B + s0 + v) * w->n_noise : NULL;
        for (int64_t r = 0; r < ns; r++) y[at(w, sz, r, ny, v)] = o[r];
        for (int64_t r = 0; r < nr; r++) y[at(w, sz, ns + r, ny, v)] = o[w->rates + r];
        for (int64_t r = 0; r < w->n_noise; r++) y[at(w, sz, ns + nr + r, ny, v)] = z[r];
        for (int64_t r = 0; r < 15; r++) x[at(w, sz, r, 15, v)] = xd[r];
        for (int64_t r = 0; r < 9; r++) b[at(w, sz, r, 9, v)] = b1d[r];
    }
}

/* DivergenceMonitor.all_fine on the vehicles of chunk c, by its limits (a NaN fails both
   comparisons); the reference and the wind are tested once per period by the caller. */
static int chunk_fine(qn_model *m, const qn_window *w, size_t c) {
    const int64_t s0 = w->start[c], sz = w->size[c];
    const double *blk = m->dst[c * m->n_out + 1];
    for (int64_t v = 0; v < sz; v++) {
        const double *o = w->out + (s0 + v) * w->n_outputs;
        for (int64_t i = 0; i < w->n_lim; i++) {
            const int64_t col = w->lim_at[2 * i + 1];
            const double x = w->lim_at[2 * i] ? blk[at(w, sz, col, w->n_col, v)] : o[col];
            if (!(x >= w->lim[2 * i] && x <= w->lim[2 * i + 1])) return 0;
        }
        if (!finite(o, w->n_states)) return 0;
    }
    return finite(blk, sz * w->n_col);
}

/* Recorder.record (period k at time t, when it is logged) and OnlineMetrics.add (row j), the
   vehicles of chunk c, by their plans (the Python side describes both). A period handed back after
   this is recorded again by the Python step. */
static void record(qn_model *m, qn_window *w, size_t c, int64_t k, double t, const double *vw, const double *xd) {
    double *log = w->log && k % w->log_every == 0 ? w->log + (k / w->log_every) * w->B * w->n_log_cols : NULL;
    double *h = w->h + w->n_h * w->j * w->B;
    const int64_t s0 = w->start[c], sz = w->size[c];
    const double *blk = m->dst[c * m->n_out + 1];
    for (int64_t v = 0; v < sz; v++) {
        const int64_t b = s0 + v;
        if (log) {
            double *row = log + b * w->n_log_cols;
            const double *o = w->out + b * w->n_outputs;
            for (int64_t p = 0; p < w->n_plan; p++) {
                const int64_t *q = w->plan + 4 * p, first = q[1], n = q[3];
                double *d = row + q[2];
                switch (q[0]) {
                case 0: d[0] = t; break;
                case 1: memcpy(d, o + first, (size_t)n * sizeof(double)); break;
                case 2: memcpy(d, xd + first, (size_t)n * sizeof(double)); break;
                case 3:
                    for (int64_t r = 0; r < n; r++) d[r] = blk[at(w, sz, first + r, w->n_col, v)];
                    break;
                default: memcpy(d, vw + 3 * b + first, (size_t)n * sizeof(double)); break;
                }
            }
        }
        for (int64_t r = 0; r < w->n_h - 1; r++) h[r * w->B + b] = blk[at(w, sz, w->h_cols[r], w->n_col, v)];
        h[(w->n_h - 1) * w->B + b] = 1.0;
    }
}

/* The rotor speed commands of chunk c into the plant's inputs: part 0, or a split period's part 1. */
static void stage_omega(qn_model *m, qn_window *w, size_t c, int64_t part) {
    const int64_t s0 = w->start[c], sz = w->size[c], n = w->split > 0 ? 8 : 4;
    const double *om = m->dst[c * m->n_out];
    for (int64_t v = 0; v < sz; v++) {
        double *u = w->inputs + (s0 + v) * w->n_inputs;
        for (int64_t r = 0; r < 4; r++) u[w->omega_in + r] = om[at(w, sz, 4 * part + r, n, v)];
    }
}

/* A wind field's airframe (quadnn.wind.field.airframe_points and hub_offsets call these too, so
   the Python loop and this one compute them once, here). The points of B vehicles, (B, 5, 3) m
   inertial: each centre x and its hubs x + R r_j, from plant outputs out (B, n_outputs; x at 0, R
   row-major at 6) and the hubs' body positions hubs (4, 3) m. */
void qn_airframe_points(const double *out, int64_t n_outputs, int64_t B, const double *hubs, double *pts) {
    for (int64_t b = 0; b < B; b++) {
        const double *o = out + b * n_outputs, *R = o + 6;
        double *p = pts + 15 * b;
        for (int i = 0; i < 3; i++) {
            p[i] = o[i];
            for (int j = 0; j < 4; j++) {
                const double *r = hubs + 3 * j;
                p[3 * (j + 1) + i] = o[i] + (R[3 * i] * r[0] + R[3 * i + 1] * r[1] + R[3 * i + 2] * r[2]);
            }
        }
    }
}

/* The plant's hub-wind inputs dvw (B, 12), rotor-major dvw_ji = w_j - w_centre, from the field
   at the airframe points fw (B, 5, 3) m/s. */
void qn_hub_offsets(const double *fw, int64_t B, double *dvw) {
    for (int64_t b = 0; b < B; b++)
        for (int r = 0; r < 12; r++) dvw[12 * b + r] = fw[15 * b + 3 + r] - fw[15 * b + r % 3];
}

/* Chunk c's plant inputs: its command (a split period's first), wind and a field's hub offsets. */
static void stage_plant(qn_model *m, qn_window *w, size_t c, const double *vw) {
    const int64_t s0 = w->start[c], sz = w->size[c];
    stage_omega(m, w, c, 0);
    for (int64_t v = 0; v < sz; v++) {
        double *u = w->inputs + (s0 + v) * w->n_inputs;
        memcpy(u + w->vw_in, vw + 3 * (s0 + v), 3 * sizeof(double));
        if (w->field) qn_hub_offsets(w->field_w + 15 * (s0 + v), 1, u + w->dvw_in);
    }
}

/* One period of the plant for the vehicles of chunks c0 .. c1 - 1 from time *t (advanced), as
   Flight.step flies it: one step of dt, or with a delay that ends inside the period (split s > 0)
   split s on the staged first command, then dt - split on the second. Returns the worst status;
   after a failed first part the second is not flown. */
static int plant_period(qn_model *m, qn_window *w, size_t c0, size_t c1, double *t) {
    const int64_t s0 = w->start[c0], n = w->start[c1 - 1] + w->size[c1 - 1] - s0;
    const double h = w->split > 0 ? w->split : w->dt;
    int worst = w->step(w->comps + s0, (size_t)n, w->inputs + s0 * w->n_inputs, *t, h, w->vr, (size_t)w->n_vr,
                        w->out + s0 * w->n_outputs, (size_t)w->n_outputs, w->status + s0);
    *t += h;
    if (w->split > 0 && worst <= 1) {
        for (size_t c = c0; c < c1; c++) stage_omega(m, w, c, 1);
        worst = w->step(w->comps + s0, (size_t)n, w->inputs + s0 * w->n_inputs, *t, w->dt - w->split, w->vr,
                        (size_t)w->n_vr, w->out + s0 * w->n_outputs, (size_t)w->n_outputs, w->status + s0);
        *t += w->dt - w->split;
    }
    return worst;
}

/* The field of chunk c at period k (Flight._field_wind): vw_total = the window's wind vw plus the
   field at each centre; 0: done, 1: a non-finite value (the period is left to the Python step, which
   stops those vehicles), -1: the callback failed. */
static int field_chunk(qn_window *w, size_t c, int64_t k, const double *vw) {
    const int64_t s0 = w->start[c], sz = w->size[c];
    qn_airframe_points(w->out + s0 * w->n_outputs, w->n_outputs, sz, w->hubs, w->field_pts + 15 * s0);
    if (w->field(k, s0, sz)) return -1;
    if (!finite(w->field_w + 15 * s0, 15 * sz)) return 1;
    for (int64_t b = s0; b < s0 + sz; b++)
        for (int r = 0; r < 3; r++) w->vw_total[3 * b + r] = vw[3 * b + r] + w->field_w[15 * b + r];
    return 0;
}

/* The window's start kept (qn_fly_chunks); 0 on success. */
static int save(qn_model *m, qn_window *w) {
    const size_t ns = m->n_out - 2, B = (size_t)w->B;
    if (!m->state0) {
        m->state0 = calloc(m->n_chunks * ns, sizeof *m->state0);
        m->fmu0 = calloc(B, sizeof *m->fmu0);
        m->out0 = malloc(B * (size_t)w->n_outputs * sizeof(double));
        if (!m->state0 || !m->fmu0 || !m->out0) return -1;
        for (size_t i = 0; i < m->n_chunks * ns; i++) {
            const size_t c = i / ns, o = 2 + i % ns;
            if (!(m->state0[i] = malloc((size_t)m->count[c * m->n_out + o] * sizeof(double)))) return -1;
        }
        m->n_fmu = B;
        m->free_state = w->free_state;
    }
    m->fmu_comps = w->comps;
    for (size_t i = 0; i < m->n_chunks * ns; i++) {
        const size_t c = i / ns, o = 2 + i % ns;
        memcpy(m->state0[i], m->dst[c * m->n_out + o], (size_t)m->count[c * m->n_out + o] * sizeof(double));
    }
    memcpy(m->out0, w->out, B * (size_t)w->n_outputs * sizeof(double));
    for (size_t b = 0; b < B; b++)
        if (w->get_state(w->comps[b], &m->fmu0[b]) > 1) return -1;
    return 0;
}

/* Back to the window's start: controller state, FMU states and outputs; the log rows of the
   window's periods empty again (NaN, as rows not yet flown are; the rows the chunks before the
   failing one wrote are all rewritten when their periods are flown again, since those vehicles
   passed every test of the window, so this only keeps the log free of rows of periods not flown). */
static int restore(qn_model *m, qn_window *w) {
    const size_t ns = m->n_out - 2, B = (size_t)w->B;
    for (size_t i = 0; i < m->n_chunks * ns; i++) {
        const size_t c = i / ns, o = 2 + i % ns;
        memcpy(m->dst[c * m->n_out + o], m->state0[i], (size_t)m->count[c * m->n_out + o] * sizeof(double));
    }
    memcpy(w->out, m->out0, B * (size_t)w->n_outputs * sizeof(double));
    for (size_t b = 0; b < B; b++)
        if (w->set_state(w->comps[b], m->fmu0[b]) > 1) return -1;
    if (w->log)
        for (int64_t k = w->k0; k < w->k0 + w->n; k++)
            if (k % w->log_every == 0)
                for (int64_t i = 0; i < w->B * w->n_log_cols; i++)
                    w->log[(k / w->log_every) * w->B * w->n_log_cols + i] = NAN;
    return 0;
}

/* The window chunk by chunk: each chunk flies all its periods before the next starts, so its
   controller state and FMU instances stay in the cache (vehicles do not interact: the same
   operations on each as period by period). 0: the window flown; 1: a period of some chunk was
   not the common case (nothing to keep: the caller restores); -1: an error. */
static int fly_chunks(qn_model *m, qn_window *w) {
    for (int64_t i = 0; i < w->n; i++)
        if (!finite(w->xd + 15 * i, 15) || !finite(w->wind + 3 * w->B * i, 3 * w->B)) return 1;
    double tm = w->time;
    for (size_t c = 0; c < m->n_chunks; c++) {
        const int64_t s0 = w->start[c], sz = w->size[c];
        tm = w->time;
        for (int64_t i = 0; i < w->n; i++) {
            const int64_t k = w->k0 + i;
            const double t = (double)k * w->dt;
            const double *vw = w->wind + 3 * w->B * i, *xd = w->xd + 15 * i;
            const double c0 = now();
            stage_inputs(m, w, c, i, xd, w->b1d + 9 * i);
            if (model_run(m, c, 0)) {
                release(m);
                return -1;
            }
            take_out(m, c, 0);
            take_out(m, c, 1);
            const double c1 = now();
            const int fine = chunk_fine(m, w, c);
            if (!fine) {
                release(m);
                return 1;
            }
            const int f = w->field ? field_chunk(w, c, k, vw) : 0;
            if (f) {
                release(m);
                if (f < 0) fail(m->error, sizeof m->error, "the wind field's callback failed", NULL);
                return f;
            }
            const double *vwc = w->field ? w->vw_total : vw;
            for (size_t o = 2; o < m->n_out; o++) take_out(m, c, o);
            m->holding = 0;
            const int64_t j = w->j;
            w->j = j + i; /* row j + i of the metrics for period k */
            record(m, w, c, k, t, vwc, xd);
            w->j = j;
            stage_plant(m, w, c, vwc);
            const double c2 = now();
            for (int64_t v = s0; v < s0 + sz; v++) w->status[v] = 0;
            const int worst = plant_period(m, w, c, c + 1, &tm);
            w->t_ctrl += c1 - c0;
            w->t_log += c2 - c1;
            w->t_plant += now() - c2;
            if (worst > 1) return 1;
        }
    }
    w->time = tm;
    w->j += w->n;
    w->done = w->n;
    return 0;
}

/* Periods k0 .. k0 + n - 1 (see qn_window): chunk by chunk where that applies, else (or when a
   period there was not the common case, from the window's start again) period by period. */
int64_t qn_fly(qn_model *m, qn_window *w) {
    w->done = 0;
    w->why = 0;
    if (m->n_chunks > 1 && w->get_state && w->set_state && w->free_state) {
        if (save(m, w)) {
            fail(m->error, sizeof m->error, "keeping the window's start failed", NULL);
            w->why = -1;
            return -1;
        }
        const int r = fly_chunks(m, w);
        if (r == 0) return 0;
        if (r < 0 || restore(m, w)) {
            w->why = -1;
            return -1;
        }
        w->done = 0;
    }
    for (int64_t i = 0; i < w->n; i++) {
        const int64_t k = w->k0 + i;
        const double t = (double)k * w->dt;
        const double *vw = w->wind + 3 * w->B * i, *xd = w->xd + 15 * i;
        double c0 = now(), t_ctrl = 0, t_log = 0;
        int fine = finite(xd, 15) && finite(vw, 3 * w->B);
        /* chunk by chunk while its outputs are in the cache: run, test, log, stage the plant */
        for (size_t c = 0; c < m->n_chunks && fine; c++) {
            stage_inputs(m, w, c, i, xd, w->b1d + 9 * i);
            if (model_run(m, c, 0)) {
                release(m);
                w->why = -1;
                return -1;
            }
            take_out(m, c, 0);
            take_out(m, c, 1);
            const double c1 = now();
            t_ctrl += c1 - c0;
            fine = chunk_fine(m, w, c);
            if (fine && w->field) {
                const int f = field_chunk(w, c, k, vw);
                if (f < 0) {
                    release(m);
                    fail(m->error, sizeof m->error, "the wind field's callback failed", NULL);
                    w->why = -1;
                    return -1;
                }
                fine = f == 0;
            }
            if (fine) {
                const double *vwc = w->field ? w->vw_total : vw;
                record(m, w, c, k, t, vwc, xd);
                stage_plant(m, w, c, vwc);
            }
            c0 = now();
            t_log += c0 - c1;
        }
        w->t_ctrl += t_ctrl;
        w->t_log += t_log;
        if (!fine) { /* left to the Python step, the controller state untouched */
            release(m);
            w->why = 1;
            return 1;
        }
        /* the controller state, committed (an output may be a view of an input: copied, not kept) */
        for (size_t c = 0; c < m->n_chunks; c++)
            for (size_t o = 2; o < m->n_out; o++) take_out(m, c, o);
        m->holding = 0;
        w->j += 1;
        const double c2 = now();
        for (int64_t b = 0; b < w->B; b++) w->status[b] = 0;
        const int worst = plant_period(m, w, 0, m->n_chunks, &w->time);
        w->t_plant += now() - c2;
        if (worst > 1) {
            w->why = 2;
            return 2;
        }
        w->done = i + 1;
    }
    return 0;
}
