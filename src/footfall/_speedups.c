/* footfall._speedups: the byte-level loops of the BVH frame block, the flight search and the
 * sequential pinning sweeps, in C.
 *
 * parse_frames(buffer, start, end, newline, n_lines, n_channels, out)
 *   Parses n_lines lines of n_channels numbers from buffer[start:end] into `out`
 *   (a writable buffer of n_lines * n_channels float64). Numbers are decimal
 *   [+-]digits[.digits][(e|E)[+-]digits]. With at most 15 digits and a power of ten
 *   within 1e22 the value is M / 10^d or M * 10^d: one IEEE operation on exact
 *   operands, so correctly rounded, the same double as Python's float(). Longer
 *   numbers go through strtod (also correctly rounded in glibc and musl).
 *   Returns (status, line, column, found):
 *     0 ok; 1 line `line` has `found` values instead of n_channels;
 *     2 the token at (line, column) is not a decimal number, or not finite, or beyond 1e9;
 *     3 the block holds `found` lines, not n_lines.
 *
 * column_spans(buffer, start, end, newline, n_lines, columns, out)
 *   For each line, the absolute [start, end) byte offsets of the tokens at the given
 *   (sorted) column indices: out is a writable int64 buffer of n_lines * len * 2.
 *   Returns 0, or -1 when a line has fewer tokens than a requested column.
 *
 * The pure-numpy fallback (footfall.textscan) gives identical results; refine_search,
 * first_landing and sequential_steps (below) have their twins in footfall.grounding.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#define MAX_ABS_VALUE 1e9 /* larger numbers are corrupt data, not motion (as footfall.bvh) */

static const double POW10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                 1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static inline int is_space(unsigned char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

/* Parse one token [p, q). Returns 0 and sets *value, or -1 when it is not a decimal number. */
static int parse_token(const unsigned char *p, const unsigned char *q, double *value) {
    const unsigned char *s = p;
    int negative = 0;
    if (s < q && (*s == '+' || *s == '-')) {
        negative = (*s == '-');
        s++;
    }
    uint64_t mantissa = 0;
    int digits = 0, significant = 0, decimals = 0, seen_dot = 0;
    for (; s < q; s++) {
        unsigned char c = *s;
        if (c >= '0' && c <= '9') {
            digits++;
            if (significant || c != '0') significant++;
            if (significant <= 18) mantissa = mantissa * 10 + (uint64_t)(c - '0');
            if (seen_dot) decimals++;
        } else if (c == '.' && !seen_dot) {
            seen_dot = 1;
        } else {
            break;
        }
    }
    if (digits == 0) return -1;
    long exponent = 0;
    if (s < q && (*s == 'e' || *s == 'E')) {
        s++;
        int exp_negative = 0;
        if (s < q && (*s == '+' || *s == '-')) {
            exp_negative = (*s == '-');
            s++;
        }
        int exp_digits = 0;
        for (; s < q && *s >= '0' && *s <= '9'; s++) {
            if (exponent < 100000) exponent = exponent * 10 + (*s - '0');
            exp_digits++;
        }
        if (exp_digits == 0) return -1;
        if (exp_negative) exponent = -exponent;
    }
    if (s != q) return -1;
    long scale = exponent - decimals;
    double v;
    if (significant <= 15 && scale >= -22 && scale <= 22) {
        v = scale >= 0 ? (double)mantissa * POW10[scale] : (double)mantissa / POW10[-scale];
    } else {
        char stack[64];
        size_t n = (size_t)(q - p);
        char *copy = n < sizeof stack ? stack : (char *)malloc(n + 1);
        if (!copy) return -1;
        memcpy(copy, p, n);
        copy[n] = 0;
        v = strtod(copy, NULL);
        if (copy != stack) free(copy);
        *value = v;
        return 0;
    }
    *value = negative ? -v : v;
    return 0;
}

static PyObject *parse_frames_impl(PyObject *self, PyObject *args) {
    Py_buffer data, out;
    Py_ssize_t start, end, n_lines, n_channels;
    int newline;
    if (!PyArg_ParseTuple(args, "y*nninnw*", &data, &start, &end, &newline, &n_lines, &n_channels, &out)) return NULL;
    if (start < 0 || end > data.len || start > end || out.len < (Py_ssize_t)(n_lines * n_channels * sizeof(double))) {
        PyBuffer_Release(&data);
        PyBuffer_Release(&out);
        PyErr_SetString(PyExc_ValueError, "parse_frames: bad bounds");
        return NULL;
    }
    const unsigned char *buf = (const unsigned char *)data.buf;
    double *values = (double *)out.buf;
    Py_ssize_t pos = start, line = 0, status = 0, column = 0, found = 0;
    Py_BEGIN_ALLOW_THREADS
    while (pos < end) {
        Py_ssize_t count = 0, bad_column = -1;
        double *row = values + (line < n_lines ? line : 0) * n_channels;
        while (pos < end && buf[pos] != (unsigned char)newline) {
            if (is_space(buf[pos])) { pos++; continue; }
            Py_ssize_t t0 = pos;
            while (pos < end && !is_space(buf[pos])) pos++;
            if (line < n_lines && count < n_channels && bad_column < 0) {
                if (parse_token(buf + t0, buf + pos, row + count) != 0 || !isfinite(row[count]) ||
                    fabs(row[count]) > MAX_ABS_VALUE)
                    bad_column = count;
            }
            count++;
        }
        /* a wrong value count says more than a bad value on the same line */
        if (line < n_lines && count != n_channels) { status = 1; found = count; break; }
        if (bad_column >= 0) { status = 2; column = bad_column; break; }
        line++;
        if (pos < end) pos++;  /* the line ending */
    }
    if (!status && line != n_lines) { status = 3; found = line; }
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&data);
    PyBuffer_Release(&out);
    return Py_BuildValue("nnnn", status, line, column, found);
}

static PyObject *column_spans(PyObject *self, PyObject *args) {
    Py_buffer data, columns, out;
    Py_ssize_t start, end, n_lines;
    int newline;
    if (!PyArg_ParseTuple(args, "y*nniny*w*", &data, &start, &end, &newline, &n_lines, &columns, &out)) return NULL;
    const unsigned char *buf = (const unsigned char *)data.buf;
    const int64_t *wanted = (const int64_t *)columns.buf;
    Py_ssize_t n_wanted = columns.len / (Py_ssize_t)sizeof(int64_t);
    int64_t *spans = (int64_t *)out.buf;
    int result = 0;
    if (start < 0 || end > data.len || out.len < (Py_ssize_t)(n_lines * n_wanted * 2 * sizeof(int64_t))) {
        PyBuffer_Release(&data);
        PyBuffer_Release(&columns);
        PyBuffer_Release(&out);
        PyErr_SetString(PyExc_ValueError, "column_spans: bad bounds");
        return NULL;
    }
    Py_BEGIN_ALLOW_THREADS
    Py_ssize_t pos = start;
    for (Py_ssize_t line = 0; line < n_lines && !result; line++) {
        Py_ssize_t count = 0, k = 0;
        int64_t *row = spans + line * n_wanted * 2;
        while (pos < end && buf[pos] != (unsigned char)newline) {
            if (is_space(buf[pos])) { pos++; continue; }
            Py_ssize_t t0 = pos;
            while (pos < end && !is_space(buf[pos])) pos++;
            if (k < n_wanted && wanted[k] == count) {
                row[2 * k] = t0;
                row[2 * k + 1] = pos;
                k++;
            }
            count++;
        }
        if (k < n_wanted) result = -1;
        if (pos < end) pos++;
    }
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&data);
    PyBuffer_Release(&columns);
    PyBuffer_Release(&out);
    return PyLong_FromLong(result);
}

/* splice(buffer, keep_from, keep_to, texts, text_ends) -> bytes
 *   buffer[keep_from[0]:keep_to[0]] + texts[0:text_ends[0]] + buffer[keep_from[1]:keep_to[1]] + ...
 *   (len(keep_from) == len(text_ends) + 1, or == len(text_ends) for a piece of the output that
 *   ends with a text): the writer's output in one allocation. */
static PyObject *splice(PyObject *self, PyObject *args) {
    Py_buffer data, from, to, texts, text_ends;
    if (!PyArg_ParseTuple(args, "y*y*y*y*y*", &data, &from, &to, &texts, &text_ends)) return NULL;
    const int64_t *a = (const int64_t *)from.buf, *b = (const int64_t *)to.buf, *t = (const int64_t *)text_ends.buf;
    Py_ssize_t n_keep = from.len / 8, n_text = text_ends.len / 8;
    PyObject *result = NULL;
    if (to.len / 8 != n_keep || (n_keep != n_text + 1 && n_keep != n_text)) {
        PyErr_SetString(PyExc_ValueError, "splice: need as many kept pieces as texts, or one more");
        goto done;
    }
    Py_ssize_t total = texts.len;
    for (Py_ssize_t k = 0; k < n_keep; k++) {
        if (a[k] < 0 || b[k] > data.len || a[k] > b[k]) {
            PyErr_SetString(PyExc_ValueError, "splice: piece out of bounds");
            goto done;
        }
        total += b[k] - a[k];
    }
    result = PyBytes_FromStringAndSize(NULL, total);
    if (!result) goto done;
    char *out = PyBytes_AS_STRING(result);
    const char *src = (const char *)data.buf, *txt = (const char *)texts.buf;
    int64_t previous_end = 0;
    for (Py_ssize_t k = 0; k < n_keep; k++) {
        memcpy(out, src + a[k], (size_t)(b[k] - a[k]));
        out += b[k] - a[k];
        if (k < n_text) {
            memcpy(out, txt + previous_end, (size_t)(t[k] - previous_end));
            out += t[k] - previous_end;
            previous_end = t[k];
        }
    }
done:
    PyBuffer_Release(&data);
    PyBuffer_Release(&from);
    PyBuffer_Release(&to);
    PyBuffer_Release(&texts);
    PyBuffer_Release(&text_ends);
    return result;
}

/* refine_search(com, takeoffs_from, takeoffs_to, lowest, reach, v_floor, landing_velocity, late, dt,
 *               gravity, tolerance, landing_weight) -> (k2, n2, error) or (-1, -1, inf)
 *   grounding.refine_flight's search: every pair (k2, n2), k2 in [takeoffs_from, takeoffs_to],
 *   n2 in [lowest[k2 - takeoffs_from], reach], ordered by (error, k2, n2); the first whose
 *   parabola through com[k2] and com[n2] stays above com (within tolerance) wins. Same
 *   operations in the same order as the numpy code (built with -ffp-contract=off), so the
 *   same doubles. v_floor and late (a cost added to each take-off's pairs) are per take-off;
 *   com and landing_velocity are per frame. */
typedef struct { double error; Py_ssize_t k2, n2; double v0; } candidate;

static int by_error(const void *a, const void *b) {
    const candidate *x = (const candidate *)a, *y = (const candidate *)b;
    int xn = isnan(x->error), yn = isnan(y->error);
    if (xn != yn) return xn - yn;  /* NaN last, as numpy's sort */
    if (!xn && x->error != y->error) return x->error < y->error ? -1 : 1;
    if (x->k2 != y->k2) return x->k2 < y->k2 ? -1 : 1;
    return (x->n2 > y->n2) - (x->n2 < y->n2);
}

static PyObject *refine_search(PyObject *self, PyObject *args) {
    Py_buffer com_buf, lowest_buf, floor_buf, landing_buf, late_buf;
    Py_ssize_t k_from, k_to, reach;
    double dt, gravity, tolerance, weight;
    if (!PyArg_ParseTuple(args, "y*nny*ny*y*y*dddd", &com_buf, &k_from, &k_to, &lowest_buf, &reach, &floor_buf,
                          &landing_buf, &late_buf, &dt, &gravity, &tolerance, &weight)) return NULL;
    const double *com = (const double *)com_buf.buf, *v_floor = (const double *)floor_buf.buf;
    const double *landing = (const double *)landing_buf.buf, *late = (const double *)late_buf.buf;
    const int64_t *lowest = (const int64_t *)lowest_buf.buf;
    Py_ssize_t n_frames = com_buf.len / 8, n_takeoffs = k_to - k_from + 1;
    PyObject *result = NULL;
    candidate *pairs = NULL;
    if (n_takeoffs < 1 || lowest_buf.len / 8 < n_takeoffs || floor_buf.len / 8 < n_takeoffs ||
        late_buf.len / 8 < n_takeoffs || k_from < 0 ||
        reach >= n_frames || landing_buf.len / 8 < n_frames) {
        PyErr_SetString(PyExc_ValueError, "refine_search: bad bounds");
        goto done;
    }
    Py_ssize_t count = 0;
    for (Py_ssize_t i = 0; i < n_takeoffs; i++)
        if (lowest[i] <= reach) count += reach - lowest[i] + 1;
    pairs = (candidate *)malloc((size_t)(count > 0 ? count : 1) * sizeof(candidate));
    if (!pairs) { PyErr_NoMemory(); goto done; }
    Py_ssize_t best_k = -1, best_n = -1;
    double best_error = INFINITY;
    Py_BEGIN_ALLOW_THREADS
    Py_ssize_t c = 0;
    const double half_g = 0.5 * gravity;
    for (Py_ssize_t i = 0; i < n_takeoffs; i++) {
        Py_ssize_t k2 = k_from + i;
        for (Py_ssize_t n2 = lowest[i]; n2 <= reach; n2++) {
            double duration = (double)(n2 - k2) * dt;
            double v0 = (com[n2] - com[k2]) / duration + half_g * duration;
            double v_landing = v0 - gravity * duration;
            pairs[c].error = fabs(v0 - v_floor[i]) + weight * fabs(v_landing - landing[n2]) + late[i];
            pairs[c].k2 = k2;
            pairs[c].n2 = n2;
            pairs[c].v0 = v0;
            c++;
        }
    }
    /* the first pair in (error, k2, n2) order whose parabola keeps above com: the least one is
     * picked and checked a few times (it is nearly always feasible), then the rest are sorted
     * and taken in order. by_error is a total order, so this finds what sorting all would */
    candidate *rest = pairs;
    Py_ssize_t remaining = c, picks = 0;
    while (remaining > 0) {
        Py_ssize_t j = 0;
        if (picks < 8) {
            for (Py_ssize_t m = 1; m < remaining; m++)
                if (by_error(&rest[m], &rest[j]) < 0) j = m;
        } else if (picks == 8) {
            qsort(rest, (size_t)remaining, sizeof(candidate), by_error);
        }
        Py_ssize_t k2 = rest[j].k2, n2 = rest[j].n2;
        int ok = 1;
        for (Py_ssize_t step = 0; step <= n2 - k2; step++) {
            double t = (double)step * dt;
            double path = com[k2] + rest[j].v0 * t - half_g * t * t;
            if (!(path - com[k2 + step] >= -tolerance)) { ok = 0; break; }
        }
        if (ok) { best_k = k2; best_n = n2; best_error = rest[j].error; break; }
        if (picks < 8) rest[j] = rest[remaining - 1];  /* unordered: fill the hole from the end */
        else rest++;  /* sorted: the next in order */
        remaining--;
        picks++;
    }
    Py_END_ALLOW_THREADS
    result = Py_BuildValue("nnd", best_k, best_n, best_error);
done:
    free(pairs);
    PyBuffer_Release(&com_buf);
    PyBuffer_Release(&lowest_buf);
    PyBuffer_Release(&floor_buf);
    PyBuffer_Release(&landing_buf);
    PyBuffer_Release(&late_buf);
    return result;
}

/* first_landing(com, k, v, dt, gravity) -> (frame or -1, lift)
 *   grounding._first_landing: the first frame after k where the parabola from (k, v) meets
 *   com, and the largest gap before it. Same operations in the same order as the numpy code. */
static PyObject *first_landing(PyObject *self, PyObject *args) {
    Py_buffer com_buf;
    Py_ssize_t k;
    double v, dt, gravity;
    if (!PyArg_ParseTuple(args, "y*ndd" "d", &com_buf, &k, &v, &dt, &gravity)) return NULL;
    const double *com = (const double *)com_buf.buf;
    Py_ssize_t n_frames = com_buf.len / 8, landed = -1;
    double lift = 0.0;
    if (k < 0 || k >= n_frames) {
        PyBuffer_Release(&com_buf);
        PyErr_SetString(PyExc_ValueError, "first_landing: k out of bounds");
        return NULL;
    }
    const double half_g = 0.5 * gravity, start = com[k];
    for (Py_ssize_t i = k + 1; i < n_frames; i++) {
        double t = (double)(i - k) * dt;
        double gap = start + v * t - half_g * t * t - com[i];
        if (gap <= 0) { landed = i; break; }
        if (gap > lift) lift = gap;
    }
    PyBuffer_Release(&com_buf);
    return Py_BuildValue("nd", landed, lift);
}

/* One transition's robust pinning step, from (*cur_x, *cur_z), ``iterations`` times reweighted
 * by the points' world speeds (a, c: the points' body-relative motion in x and z; w: their height
 * weights); ``robust``, when given, gets the last weights. The sums start from 0 and add the
 * points in order, as the Python and numpy twins do. */
static void robust_step(const double *a, const double *c, const double *w, Py_ssize_t n_points, int iterations,
                        double dt, double speed_scale, double *cur_x, double *cur_z, double *robust) {
    for (int it = 0; it < iterations; it++) {
        double sum_x = 0.0, sum_z = 0.0, total = 0.0;
        for (Py_ssize_t j = 0; j < n_points; j++) {
            double x = a[j] + *cur_x, z = c[j] + *cur_z;
            double slide = sqrt(x * x + z * z) / dt / speed_scale;
            double weight = w[j] / (1.0 + slide * slide);
            if (robust) robust[j] = weight;
            sum_x += weight * a[j];
            sum_z += weight * c[j];
            total += weight;
        }
        *cur_x = -sum_x / total;
        *cur_z = -sum_z / total;
    }
}

/* Every transition's robust pinning step (robust_step) into out (transitions, 2), in sweep order
 * (backwards with reverse). Each starts from its own row of ``starts`` (transitions, 2), or, with
 * starts NULL, from the step before it in the sweep (the first from (x0, z0)); ``robust``, when
 * given, gets each transition's last weights (transitions, points). */
static void pinning_sweep(const double *along, const double *across, const double *weight, Py_ssize_t n,
                          Py_ssize_t n_points, const double *starts, double x0, double z0, int reverse,
                          int iterations, double dt, double speed_scale, double *out, double *robust) {
    double cur_x = x0, cur_z = z0;
    for (Py_ssize_t t = 0; t < n; t++) {
        Py_ssize_t i = reverse ? n - 1 - t : t;
        if (starts) { cur_x = starts[2 * i]; cur_z = starts[2 * i + 1]; }
        robust_step(along + i * n_points, across + i * n_points, weight + i * n_points, n_points, iterations, dt,
                    speed_scale, &cur_x, &cur_z, robust ? robust + i * n_points : NULL);
        out[2 * i] = cur_x;
        out[2 * i + 1] = cur_z;
    }
}

/* pinning_steps(along, across, weight, n_points, starts, start_x, start_z, reverse, dt, speed_scale,
 *               iterations, out, robust) -> None
 *   grounding._pinning_steps' robust steps (pinning_sweep): along/across/weight are (transitions,
 *   points) C-contiguous doubles, out is (transitions, 2). ``starts`` (transitions, 2) starts each
 *   transition from its own row (the refine); empty, from the step before it in the sweep,
 *   forwards or backwards with reverse, the first from (start_x, start_z) (_sequential_steps).
 *   ``robust`` (transitions, points), unless empty, gets the last weights. Same operations in the
 *   same order as the Python twins (built with -ffp-contract=off), so the same doubles. */
static PyObject *pinning_steps(PyObject *self, PyObject *args) {
    Py_buffer along_buf, across_buf, weight_buf, starts_buf, out_buf, robust_buf;
    Py_ssize_t n_points;
    double start_x, start_z, dt, speed_scale;
    int reverse, iterations;
    if (!PyArg_ParseTuple(args, "y*y*y*ny*ddiddiw*w*", &along_buf, &across_buf, &weight_buf, &n_points, &starts_buf,
                          &start_x, &start_z, &reverse, &dt, &speed_scale, &iterations, &out_buf, &robust_buf))
        return NULL;
    PyObject *result = NULL;
    Py_ssize_t n = n_points > 0 ? along_buf.len / 8 / n_points : 0;
    if (n_points < 1 || across_buf.len != along_buf.len || weight_buf.len != along_buf.len || out_buf.len / 8 < 2 * n ||
        (starts_buf.len != 0 && starts_buf.len / 8 < 2 * n) || (robust_buf.len != 0 && robust_buf.len != along_buf.len)) {
        PyErr_SetString(PyExc_ValueError, "pinning_steps: bad shapes");
        goto done;
    }
    const double *along = (const double *)along_buf.buf, *across = (const double *)across_buf.buf;
    const double *weight = (const double *)weight_buf.buf;
    const double *starts = starts_buf.len ? (const double *)starts_buf.buf : NULL;
    double *out = (double *)out_buf.buf, *robust = robust_buf.len ? (double *)robust_buf.buf : NULL;
    Py_BEGIN_ALLOW_THREADS
    pinning_sweep(along, across, weight, n, n_points, starts, start_x, start_z, reverse, iterations, dt, speed_scale,
                  out, robust);
    Py_END_ALLOW_THREADS
    Py_INCREF(Py_None);
    result = Py_None;
done:
    PyBuffer_Release(&along_buf);
    PyBuffer_Release(&across_buf);
    PyBuffer_Release(&weight_buf);
    PyBuffer_Release(&starts_buf);
    PyBuffer_Release(&out_buf);
    PyBuffer_Release(&robust_buf);
    return result;
}

static PyMethodDef methods[] = {
    {"first_landing", first_landing, METH_VARARGS, "first_landing(com, k, v, dt, gravity) -> (frame or -1, lift)"},
    {"refine_search", refine_search, METH_VARARGS,
     "refine_search(com, takeoffs_from, takeoffs_to, lowest, reach, v_floor, landing_velocity, late, dt, gravity, "
     "tolerance, landing_weight) -> (k2, n2, error)"},
    {"pinning_steps", pinning_steps, METH_VARARGS,
     "pinning_steps(along, across, weight, n_points, starts, start_x, start_z, reverse, dt, speed_scale, iterations, "
     "out, robust) -> None"},
    {"splice", splice, METH_VARARGS, "splice(buffer, keep_from, keep_to, texts, text_ends) -> bytes"},
    {"parse_frames", parse_frames_impl, METH_VARARGS,
     "parse_frames(buffer, start, end, newline, n_lines, n_channels, out) -> (status, line, column, found)"},
    {"column_spans", column_spans, METH_VARARGS,
     "column_spans(buffer, start, end, newline, n_lines, columns, out) -> 0 or -1"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_speedups", "footfall's byte-level loops", -1, methods};

PyMODINIT_FUNC PyInit__speedups(void) {
    return PyModule_Create(&module);
}
