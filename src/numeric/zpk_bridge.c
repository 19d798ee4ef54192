/* zpk_bridge.c: zeros by the bridges of the link graph, each exact, and the blocks between them. */
#include "tfgen/graph.h"
#include "tfgen/status.h"
#include "numeric/zpk_internal.h"

#include <stdlib.h>
#include <string.h>

/* Masses i != j are joined by a link (exact: the off-diagonals of B and K
 * are sums of link values, zero only where there is none). */
static int joined(const tf_ss *ss, size_t i, size_t j)
{
    size_t nd = ss->n_dof;

    return ss->bmat[i + j * nd] != 0.0 || ss->kmat[i + j * nd] != 0.0;
}

/* The link graph of the degrees of freedom, read off B and K (parallel
 * links are one entry there, as they are one impedance c s + k). */
int tf_zpk_ss_graph(const tf_ss *ss, tf_graph **out)
{
    size_t nd = ss->n_dof, i, q, ne = 0;
    tf_graph_edge *e;
    int rc;

    for (i = 0; i < nd; i++)
        for (q = i + 1; q < nd; q++)
            ne += joined(ss, i, q);
    if ((e = malloc((ne ? ne : 1) * sizeof *e)) == NULL)
        return TF_ENOMEM;
    ne = 0;
    for (i = 0; i < nd; i++)
        for (q = i + 1; q < nd; q++)
            if (joined(ss, i, q)) {
                e[ne].a = i;
                e[ne].b = q;
                e[ne++].spring = ss->kmat[i + q * nd] != 0.0;
            }
    rc = tf_graph_alloc(nd, e, ne, out, NULL);
    free(e);
    return rc;
}

/* The state space (paper's interleaved order) of the masses member[0..m)
 * with every other link to ground, force at mass f, output at mass j. */
static void sub_ss(const tf_ss *ss, const size_t *member, size_t m, size_t f, size_t j, double *a,
                   double *b, double *c)
{
    size_t nd = ss->n_dof, n = 2 * m, p, q;

    memset(a, 0, n * n * sizeof *a);
    memset(b, 0, n * sizeof *b);
    memset(c, 0, n * sizeof *c);
    for (p = 0; p < m; p++) {
        size_t mp = member[p];

        for (q = 0; q < m; q++) {
            size_t mq = member[q];

            a[2 * p + 2 * q * n] = -ss->bmat[mp + mq * nd] / ss->mvec[mp];
            a[2 * p + (2 * q + 1) * n] = -ss->kmat[mp + mq * nd] / ss->mvec[mp];
        }
        a[2 * p + 1 + 2 * p * n] = 1.0;
        if (mp == f)
            b[2 * p] = 1.0 / ss->mvec[mp];
        if (mp == j)
            c[2 * p + 1] = 1.0;
    }
}

/* The zeros of the block of masses labelled lab in block[], from mass f to
 * mass j, appended at zero[*nz..] (at most cap in all); member is scratch
 * of n_dof entries. */
static int block_zeros(const tf_ss *ss, const size_t *block, size_t lab, size_t f, size_t j,
                       size_t *member, double complex *zero, size_t *nz, size_t cap, char *err)
{
    size_t nd = ss->n_dof, m = 0, n, r = 0, v;
    double *a, *b, *c, gain;
    int gexp;
    int rc;

    for (v = 0; v < nd; v++)
        if (block[v] == lab)
            member[m++] = v;
    n = 2 * m;
    a = malloc(n * n * sizeof *a);
    b = malloc(n * sizeof *b);
    c = malloc(n * sizeof *c);
    if (!a || !b || !c) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    sub_ss(ss, member, m, f, j, a, b, c);
    if ((rc = tf_zpk_markov(n, a, b, c, &r, &gain, &gexp, err)) != TF_OK)
        goto done;
    if (*nz + (n - r) > cap) {
        rc = tf_status_set(err, TF_ENUMERIC, "the structured zero count exceeds n - r");
        goto done;
    }
    if ((rc = tf_zpk_best_zeros(n, a, b, c, r, zero + *nz, err)) == TF_OK)
        *nz += n - r;
done:
    free(a);
    free(b);
    free(c);
    return rc;
}

/*
 * Zeros by the structure of the model.  The displacement of mass j per unit
 * force at mass f is [D(s)^-1]_jf with D(s) = M s^2 + B s + K, whose graph
 * is the link graph, so its numerator is the (f, j) cofactor of D.  When a
 * link e = (u, v) with impedance z_e = c s + k is a bridge that separates f
 * (on u's side, Gf) from j (on v's side, Gj), the rank-one coupling gives,
 * by the Sherman-Morrison formula, the exact factorisation
 *
 *   N_jf(D) = z_e  N_uf(D[Gf])  N_jv(D[Gj]),
 *
 * D[G] the principal submatrix (the masses of G, every link leaving G
 * acting as a link to ground).  Cutting every bridge that separates f from
 * j (tf_graph_separating) leaves blocks with no such bridge inside, whose
 * zeros come from the system pencil (tf_zpk_pencil_zeros).  Every such bridge
 * contributes its zero -k/c exactly (0 for a damper alone, none for a
 * spring alone): the zeros of lightly damped links far beyond |A|, and the
 * multiple zeros of equal links, which no normwise-stable method on the
 * whole pencil delivers, come out exact, and a chain or tree reduces to
 * links and small clamped subsystems.  It needs every mass joined to f
 * (masses out of its reach add their own poles as cancelling zeros, which
 * only the whole pencil counts): TF_EINPUT otherwise.
 */
int tf_zpk_split_zeros(const tf_ss *ss, tf_graph *g, size_t f, size_t j, double complex *zero,
                       size_t *nz, size_t cap, char *err)
{
    size_t nd = ss->n_dof, nb, b, v;
    size_t *s = malloc(4 * nd * sizeof *s), *near_to = s, *near_from = s + nd, *block = s + 2 * nd;
    int rc = TF_OK;

    if (s == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    nb = tf_graph_separating(g, f, j, near_to, near_from, block);
    for (v = 0; v < nd && nb != TF_GRAPH_NONE; v++)
        if (block[v] == TF_GRAPH_NONE)
            nb = TF_GRAPH_NONE;
    if (nb == TF_GRAPH_NONE) {
        rc = tf_status_set(err, TF_EINPUT, "a mass is not joined to the force");
        goto done;
    }
    /* Each bridge gives its exact zero, in order from j toward f. */
    for (b = 0; b < nb; b++) {
        double cc = -ss->bmat[near_from[b] + near_to[b] * nd];
        double kk = -ss->kmat[near_from[b] + near_to[b] * nd];

        if (cc != 0.0) {
            if (*nz >= cap) {
                rc = tf_status_set(err, TF_ENUMERIC, "structured zero count exceeds n - r");
                goto done;
            }
            zero[(*nz)++] = kk == 0.0 ? 0.0 : -kk / cc;
        }
    }
    /* Block b is entered (from f's side) at near_to[b], or at f, and left
     * toward j at near_from[b - 1], or at j. */
    for (b = 0; b <= nb && rc == TF_OK; b++)
        rc = block_zeros(ss, block, b, b < nb ? near_to[b] : f, b == 0 ? j : near_from[b - 1],
                         s + 3 * nd, zero, nz, cap, err);
done:
    free(s);
    return rc;
}
