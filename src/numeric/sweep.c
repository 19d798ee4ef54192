/* sweep.c: parameter sweeps: the model re-analysed at each value, its peaks tabulated. */
#include "tfgen/sweep.h"
#include "tfgen/drive.h"
#include "tfgen/driveresp.h"
#include "tfgen/peaks.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Parses a finite decimal number that fills text[0..len) exactly. */
static int number(const char *text, size_t len, double *v)
{
    char buf[64], *end;

    if (len == 0 || len >= sizeof buf)
        return 0;
    memcpy(buf, text, len);
    buf[len] = '\0';
    /* Decimal only, as --set and a model file read it. */
    if (strspn(buf, "0123456789+-.eE") != len)
        return 0;
    errno = 0;
    *v = strtod(buf, &end);
    return *end == '\0' && errno != ERANGE && isfinite(*v);
}

int tf_sweep_parse(const char *text, tf_sweep_spec *s, char *err)
{
    const char *eq = strchr(text, '='), *c1, *c2, *c3, *e;
    char nbuf[32], *end;
    size_t len;
    unsigned long long n;

    memset(s, 0, sizeof *s);
    if (eq == NULL || eq == text || (size_t)(eq - text) >= sizeof s->name)
        goto syntax;
    memcpy(s->name, text, (size_t)(eq - text));
    c1 = strchr(eq + 1, ':');
    c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (c2 == NULL)
        goto syntax;
    c3 = strchr(c2 + 1, ':');
    if (!number(eq + 1, (size_t)(c1 - eq - 1), &s->from) ||
        !number(c1 + 1, (size_t)(c2 - c1 - 1), &s->to))
        return tf_status_set(err, TF_EINPUT, "%s: FROM and TO must be finite numbers", text);
    e = c3 ? c3 : c2 + 1 + strlen(c2 + 1);
    len = (size_t)(e - c2 - 1);
    if (len == 0 || len >= sizeof nbuf || strspn(c2 + 1, "0123456789") < len)
        return tf_status_set(err, TF_EINPUT, "%s: N must be a positive integer", text);
    memcpy(nbuf, c2 + 1, len);
    nbuf[len] = '\0';
    errno = 0;
    n = strtoull(nbuf, &end, 10);
    if (errno == ERANGE || n == 0 || n > TF_SWEEP_MAX_VALUES)
        return tf_status_set(err, TF_EINPUT, "%s: N must be 1 to %u", text,
                             (unsigned)TF_SWEEP_MAX_VALUES);
    s->n = (size_t)n;
    if (c3 != NULL) {
        if (strcmp(c3 + 1, "log") != 0)
            return tf_status_set(err, TF_EINPUT,
                                 "%s: expected ':log' or nothing after N, got ':%s'", text, c3 + 1);
        s->log = 1;
        if (!(s->from > 0.0 && s->to > 0.0))
            return tf_status_set(err, TF_EINPUT, "%s: a log sweep needs FROM, TO > 0", text);
    }
    if (s->n == 1 && s->to != s->from)
        return tf_status_set(err, TF_EINPUT, "%s: one value needs TO = FROM", text);
    return TF_OK;
syntax:
    return tf_status_set(
        err, TF_EINPUT,
        "%s: expected NAME=FROM:TO:N or "
        "NAME=FROM:TO:N:log (NAME a model parameter: mass.NAME, link.NAME.k, link.NAME.c)",
        text);
}

double tf_sweep_value(const tf_sweep_spec *s, size_t i)
{
    double t;

    if (s->n == 1 || i == 0)
        return s->from;
    if (i + 1 == s->n)
        return s->to;
    t = (double)i / (double)(s->n - 1);
    if (s->log)
        return exp(log(s->from) + t * (log(s->to) - log(s->from)));
    return s->from + t * (s->to - s->from);
}

int tf_sweep_model(const tf_model *m, const tf_sweep_spec *s, size_t i, tf_model **out, char *err)
{
    char assignment[sizeof s->name + 40];
    tf_model *c = tf_model_copy(m);
    int rc;

    *out = NULL;
    if (c == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    /* %.17g round-trips the double exactly through tf_model_set's strtod. */
    snprintf(assignment, sizeof assignment, "%s=%.17g", s->name, tf_sweep_value(s, i));
    if ((rc = tf_model_set(c, assignment, err)) != TF_OK) {
        tf_model_free(c);
        return rc;
    }
    *out = c;
    return TF_OK;
}

/* Adds what a search left out to *sk (the first reason kept). */
static void add_skips(const tf_peaks_set *s, double value, const tf_sweep_spec *spec,
                      tf_sweep_skips *sk)
{
    size_t k;

    for (k = 0; k < s->p; k++) {
        const tf_peaks_skip *ps = &s->skip[k];

        if ((ps->dropped > 0 || ps->unevaluated > 0) && sk->dropped + sk->unevaluated == 0) {
            if (ps->dropped > 0)
                tf_status_set(sk->first, TF_OK, "%s at %.17g: output %zu: %s", spec->name, value,
                              k + 1, ps->why);
            else
                tf_status_set(sk->first, TF_OK,
                              "%s at %.17g: output %zu: no gain at %zu frequencies from %.6g to "
                              "%.6g Hz",
                              spec->name, value, k + 1, ps->unevaluated,
                              ps->uneval_lo / (2.0 * M_PI), ps->uneval_hi / (2.0 * M_PI));
        }
        sk->dropped += ps->dropped;
        sk->unevaluated += ps->unevaluated;
    }
}

/* Appends the set's peaks at value vi to *row (grown). */
static int append_rows(const tf_peaks_set *s, double value, tf_sweep_row **row, size_t *nrow,
                       size_t *cap, char *err)
{
    size_t k, i;

    for (k = 0; k < s->p; k++) {
        size_t np = s->npeak[k];

        if (*nrow + np > *cap) {
            size_t ncap = 2 * (*nrow + np) + 16;
            tf_sweep_row *r = realloc(*row, ncap * sizeof *r);

            if (r == NULL)
                return tf_status_set(err, TF_ENOMEM, "out of memory");
            *row = r;
            *cap = ncap;
        }
        for (i = 0; i < np; i++) {
            tf_sweep_row *r = &(*row)[(*nrow)++];

            r->value = value;
            r->output = k;
            r->peak = i + 1;
            r->omega = s->peak[k][i].omega;
            r->mag_db = s->peak[k][i].mag_db;
        }
    }
    return TF_OK;
}

/* The search of a drive (any input and outputs, drive.h), through the
 * weighting when o has one, as --peaks searches it (tf_driveresp_search). */
static int drive_peaks(const tf_model *mv, const tf_out *out, size_t p, const tf_sweep_opts *o,
                       tf_peaks_set **s, char *err)
{
    tf_drive *d = NULL;
    int rc;

    if ((rc = tf_drive_build(mv, out, p, &d, err)) == TF_OK)
        rc = tf_driveresp_search(d, o->quantity, o->weighting, &o->grid, NULL, s, err);
    tf_drive_free(d);
    return rc;
}

/* The peaks of every output at one value: appended to *row (grown).  A
 * model of TF_PEAKS_SPARSE_MIN masses or more is searched by the sparse
 * solve (no zeros), a smaller one by the Hessenberg search on the detail
 * of the quantity's poles and zeros. */
static int value_peaks(const tf_model *m, const tf_out *outs, size_t p, const tf_sweep_opts *o,
                       size_t vi, tf_sweep_row **row, size_t *nrow, size_t *cap, tf_sweep_skips *sk,
                       char *err)
{
    tf_model *mv = NULL;
    tf_ss *ss = NULL;
    tf_zpk *z = NULL;
    tf_peaks_set *s = NULL;
    size_t *out = malloc((p ? p : 1) * sizeof *out), k;
    int plain = m->input == TF_INPUT_FORCE && o->weighting == TF_WEIGHT_NONE, rc;

    if (out == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (k = 0; k < p; k++) {
        plain &= outs[k].kind == TF_OUT_MASS;
        out[k] = outs[k].a;
    }
    if ((rc = tf_sweep_model(m, &o->spec, vi, &mv, err)) != TF_OK)
        goto done;
    if (!plain)
        rc = drive_peaks(mv, outs, p, o, &s, err);
    else if ((rc = tf_ss_build(mv, out, p, &ss, err)) != TF_OK)
        goto done;
    else if (mv->n_mass >= TF_PEAKS_SPARSE_MIN)
        rc = tf_peaks_search_sparse(mv, out, p, ss, o->quantity, &o->grid, NULL, &s, err);
    else if ((rc = tf_zpk_build_rough(ss, o->quantity, &z, err)) == TF_OK)
        rc = tf_peaks_search(ss, z, o->quantity, &o->grid, NULL, &s, err);
    if (rc != TF_OK)
        goto done;
    add_skips(s, tf_sweep_value(&o->spec, vi), &o->spec, sk);
    rc = append_rows(s, tf_sweep_value(&o->spec, vi), row, nrow, cap, err);
done:
    free(out);
    tf_peaks_set_free(s);
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_model_free(mv);
    return rc;
}

/* One value of a sweep, as a job either thread may take: its rows, what
 * its search left out, and its status. */
typedef struct {
    tf_sweep_row *row;
    size_t nrow, cap;
    tf_sweep_skips sk;
    int rc;
    char err[TF_ERRLEN];
} value_job;

/* The values of a sweep and what the threads share. */
typedef struct {
    const tf_model *m;
    const tf_out *out;
    size_t p;
    const tf_sweep_opts *o;
    value_job *job; /* o->spec.n */
    atomic_size_t next;
    atomic_int stop; /* a value failed: take no more */
} value_queue;

/* Takes the sweep's values in turn until none is left, or one failed
 * (every value before it was taken before it, and ends).  Each value's
 * search is its own (a model, a state space and workspaces of its own),
 * and its answers do not depend on the threads it runs on (peaks.h), so
 * the values may go to whichever thread is free. */
static void *value_thread(void *arg)
{
    value_queue *q = arg;
    size_t vi;

    while (!atomic_load(&q->stop) && (vi = atomic_fetch_add(&q->next, 1)) < q->o->spec.n) {
        value_job *j = &q->job[vi];

        j->rc =
            value_peaks(q->m, q->out, q->p, q->o, vi, &j->row, &j->nrow, &j->cap, &j->sk, j->err);
        if (j->rc != TF_OK)
            atomic_store(&q->stop, 1);
    }
    return NULL;
}

/*
 * Every value's peaks, two values at a time: each value's search runs
 * serial phases (the modes' eigenvectors, the clusters, the grid's
 * deepening) where a second value fills the other core.  The rows and the
 * notes are then put together in the order of the values, and the first
 * value that failed speaks, as one value after another would have them.
 */
int tf_sweep_run_noted(const tf_model *m, const tf_out *out, size_t p, const tf_sweep_opts *o,
                       tf_sweep_row **row, size_t *nrow, tf_sweep_skips *skips, char *err)
{
    const size_t n = o->spec.n;
    value_queue q;
    pthread_t th;
    size_t vi, total = 0, at = 0;
    int threaded = 0, rc = TF_OK;

    *row = NULL;
    *nrow = 0;
    memset(skips, 0, sizeof *skips);
    q.m = m;
    q.out = out;
    q.p = p;
    q.o = o;
    atomic_init(&q.next, 0);
    atomic_init(&q.stop, 0);
    if ((q.job = calloc(n ? n : 1, sizeof *q.job)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu values", n);
    if (n >= 2)
        threaded = pthread_create(&th, NULL, value_thread, &q) == 0;
    value_thread(&q);
    if (threaded)
        pthread_join(th, NULL);
    for (vi = 0; vi < n && rc == TF_OK; vi++) {
        value_job *j = &q.job[vi];

        if ((rc = j->rc) != TF_OK) {
            tf_status_set(err, rc, "%s at %.17g: %s", o->spec.name, tf_sweep_value(&o->spec, vi),
                          j->err);
            break;
        }
        if (j->sk.dropped + j->sk.unevaluated > 0 && skips->dropped + skips->unevaluated == 0)
            memcpy(skips->first, j->sk.first, sizeof skips->first);
        skips->dropped += j->sk.dropped;
        skips->unevaluated += j->sk.unevaluated;
        total += j->nrow;
    }
    if (rc == TF_OK && total > 0 && (*row = malloc(total * sizeof **row)) == NULL)
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu peaks", total);
    for (vi = 0; rc == TF_OK && vi < n; vi++) {
        if (q.job[vi].nrow > 0)
            memcpy(*row + at, q.job[vi].row, q.job[vi].nrow * sizeof **row);
        at += q.job[vi].nrow;
    }
    if (rc == TF_OK)
        *nrow = total;
    else
        memset(skips, 0, sizeof *skips);
    for (vi = 0; vi < n; vi++)
        free(q.job[vi].row);
    free(q.job);
    return rc;
}

int tf_sweep_run(const tf_model *m, const size_t *mass, size_t p, const tf_sweep_opts *o,
                 tf_sweep_row **row, size_t *nrow, char *err)
{
    tf_out *out = calloc(p ? p : 1, sizeof *out);
    tf_sweep_skips sk;
    size_t k;
    int rc;

    if (out == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (k = 0; k < p; k++)
        out[k].a = mass[k]; /* TF_OUT_MASS */
    rc = tf_sweep_run_noted(m, out, p, o, row, nrow, &sk, err);
    free(out);

    if (rc == TF_OK && sk.dropped + sk.unevaluated > 0) {
        /* Without a place for the note, a gap is a failure, never silent. */
        free(*row);
        *row = NULL;
        *nrow = 0;
        return tf_status_set(err, TF_ENUMERIC, "%s", sk.first);
    }
    return rc;
}
