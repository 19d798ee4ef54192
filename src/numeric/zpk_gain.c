/* zpk_gain.c: relative degree and gain from the structure of the Markov parameters. */
#include "tfgen/status.h"
#include "numeric/zpk_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Breadth-first distances in the graph of A's nonzeros (an edge j -> i
 * where a_ij != 0) from the states marked in start[] (forward) or, with
 * back set, to them (backward), into d[0..n) (n: unreachable). */
static void state_bfs(size_t n, const double *a, const double *start, int back, size_t *d,
                      size_t *queue)
{
    size_t head = 0, tail = 0, i, x;

    for (i = 0; i < n; i++) {
        d[i] = start[i] != 0.0 ? 0 : n;
        if (d[i] == 0)
            queue[tail++] = i;
    }
    while (head < tail) {
        x = queue[head++];
        for (i = 0; i < n; i++) {
            double e = back ? a[x + i * n] : a[i + x * n];

            if (e != 0.0 && d[i] == n) {
                d[i] = d[x] + 1;
                queue[tail++] = i;
            }
        }
    }
}

/*
 * The relative degree r and the first nonzero Markov parameter
 * c A^(r-1) b = gain 2^gexp, from the structure rather than by testing
 * powers against 0.  r - 1 is the length of the shortest walk from b's
 * states to c's in the graph of A's nonzeros (exact: 2 plus the shortest
 * path of links from force to output, a damper costing 1 and a spring
 * alone 2).  Every walk of that length is a shortest one, so it visits only
 * states at forward distance d and backward distance r - 1 - d at its
 * step d, and it has no diagonal step: its product is positive (the
 * off-diagonal entries of A are k/m, c/m and 1), the sum does not cancel,
 * and the powers are formed on those states alone, scaled by powers of 2
 * (exactly) so that a long chain neither overflows nor underflows.
 */
int tf_zpk_markov(size_t n, const double *a, const double *b, const double *c, size_t *reldeg,
                  double *gain, int *gexp, char *err)
{
    size_t i, j, r, step, best = n, *fwd = malloc(n * sizeof *fwd);
    size_t *bwd = malloc(n * sizeof *bwd), *queue = malloc(n * sizeof *queue);
    double *v = malloc(n * sizeof *v), *t = malloc(n * sizeof *t), s = 0.0;
    int rc = TF_OK, e, total = 0;

    if (!v || !t || !fwd || !bwd || !queue) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    state_bfs(n, a, b, 0, fwd, queue);
    state_bfs(n, a, c, 1, bwd, queue);
    for (i = 0; i < n; i++)
        if (c[i] != 0.0 && fwd[i] < best)
            best = fwd[i];
    if (best == n) {
        rc = tf_status_set(err, TF_EINPUT,
                           "an output does not respond to the force (all Markov "
                           "parameters are 0)");
        goto done;
    }
    r = best + 1;
    for (i = 0; i < n; i++)
        v[i] = fwd[i] == 0 && bwd[i] == best ? b[i] : 0.0;
    for (step = 1; step <= best; step++) {
        double big = 0.0;

        memset(t, 0, n * sizeof *t);
        for (j = 0; j < n; j++)
            if (v[j] != 0.0)
                for (i = 0; i < n; i++)
                    t[i] += a[i + j * n] * v[j];
        for (i = 0; i < n; i++) {
            if (fwd[i] != step || bwd[i] != best - step)
                t[i] = 0.0;
            big = fmax(big, fabs(t[i]));
        }
        if (big > 0.0) {
            frexp(big, &e);
            for (i = 0; i < n; i++)
                t[i] = ldexp(t[i], -e);
            total += e;
        }
        memcpy(v, t, n * sizeof *v);
    }
    for (i = 0; i < n; i++)
        s += c[i] * v[i];
    if (s == 0.0) {
        rc = tf_status_set(err, TF_ENUMERIC,
                           "the first nonzero Markov parameter (r = %zu) "
                           "underflows",
                           r);
        goto done;
    }
    *reldeg = r;
    *gain = s;
    *gexp = total;
done:
    free(v);
    free(t);
    free(fwd);
    free(bwd);
    free(queue);
    return rc;
}
