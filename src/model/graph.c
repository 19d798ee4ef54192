/* graph.c: the link graph: incidence lists, parts by union-find, reach, Tarjan's bridges. */
#include "tfgen/graph.h"
#include "tfgen/status.h"

#include <stdlib.h>
#include <string.h>

struct tf_graph {
    size_t n;
    tf_graph_link *link;   /* incidences, mass by mass: link[lstart[v] .. lstart[v + 1]) */
    size_t *lstart;        /* n + 1 */
    size_t *nb;            /* distinct neighbours: nb[nstart[v] .. nstart[v + 1]) */
    size_t *nstart;        /* n + 1 */
    unsigned char *bridge; /* parallel to nb: the connection is a bridge */
    unsigned char *cut;    /* parallel to nb: scratch of tf_graph_separating */
    size_t *comp;          /* every edge: component of each mass, by first mass */
    size_t *float_part;    /* per mass: floating part or TF_GRAPH_NONE */
    size_t *spring_part;   /* per mass: spring-free part or TF_GRAPH_NONE */
    size_t n_float, n_spring;
    size_t *queue, *parent; /* scratch, n each */
};

void tf_graph_free(tf_graph *g)
{
    if (g == NULL)
        return;
    free(g->link);
    free(g->lstart);
    free(g->nb);
    free(g->nstart);
    free(g->bridge);
    free(g->cut);
    free(g->comp);
    free(g->float_part);
    free(g->spring_part);
    free(g->queue);
    free(g->parent);
    free(g);
}

static int cmp_link(const void *pa, const void *pb)
{
    const tf_graph_link *a = pa, *b = pb;

    if (a->other != b->other)
        return a->other < b->other ? -1 : 1; /* TF_GROUND, the largest size_t, sorts last */
    return a->edge < b->edge ? -1 : a->edge > b->edge;
}

/* The incidence lists, each sorted as tf_graph_links promises. */
static void build_links(tf_graph *g, const tf_graph_edge *edge, size_t n_edge, size_t *fill)
{
    size_t n = g->n, i;

    for (i = 0; i < n_edge; i++) {
        g->lstart[edge[i].a + 1]++;
        if (edge[i].b != TF_GROUND)
            g->lstart[edge[i].b + 1]++;
    }
    for (i = 0; i < n; i++)
        g->lstart[i + 1] += g->lstart[i];
    for (i = 0; i < n_edge; i++) {
        size_t a = edge[i].a, b = edge[i].b;
        tf_graph_link *e = &g->link[g->lstart[a] + fill[a]++];

        e->other = b;
        e->edge = i;
        if (b != TF_GROUND) {
            e = &g->link[g->lstart[b] + fill[b]++];
            e->other = a;
            e->edge = i;
        }
    }
    for (i = 0; i < n; i++)
        qsort(g->link + g->lstart[i], g->lstart[i + 1] - g->lstart[i], sizeof *g->link, cmp_link);
}

/* The distinct neighbours, read off the sorted incidence lists. */
static void build_neighbours(tf_graph *g)
{
    size_t v, e, k = 0;

    for (v = 0; v < g->n; v++) {
        g->nstart[v] = k;
        for (e = g->lstart[v]; e < g->lstart[v + 1]; e++) {
            size_t q = g->link[e].other;

            if (q != TF_GROUND && (k == g->nstart[v] || g->nb[k - 1] != q))
                g->nb[k++] = q;
        }
    }
    g->nstart[g->n] = k;
}

static size_t uf_find(size_t *parent, size_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

/*
 * Labels the components of the edges (springs only, or all) in comp[]
 * and the ungrounded ones in part[], each numbered in order of first mass;
 * returns how many are ungrounded.  uf, num and pnum are scratch of n
 * entries, grounded of n bytes.
 */
static size_t label_parts(const tf_graph *g, const tf_graph_edge *edge, size_t n_edge,
                          int springs_only, size_t *scratch, unsigned char *grounded, size_t *comp,
                          size_t *part)
{
    size_t n = g->n, i, count = 0, ncomp = 0;
    size_t *uf = scratch, *num = scratch + n, *pnum = scratch + 2 * n;

    for (i = 0; i < n; i++) {
        uf[i] = i;
        grounded[i] = 0;
        num[i] = TF_GRAPH_NONE;
    }
    for (i = 0; i < n_edge; i++)
        if ((!springs_only || edge[i].spring) && edge[i].b != TF_GROUND) {
            size_t a = uf_find(uf, edge[i].a), b = uf_find(uf, edge[i].b);

            if (a != b)
                uf[a] = b;
        }
    for (i = 0; i < n_edge; i++)
        if ((!springs_only || edge[i].spring) && edge[i].b == TF_GROUND)
            grounded[uf_find(uf, edge[i].a)] = 1;
    for (i = 0; i < n; i++) {
        size_t r = uf_find(uf, i);

        if (num[r] == TF_GRAPH_NONE) {
            num[r] = ncomp++;
            pnum[r] = grounded[r] ? TF_GRAPH_NONE : count++;
        }
        comp[i] = num[r];
        part[i] = pnum[r];
    }
    return count;
}

/*
 * Tarjan's bridges over every component, by an iterative depth-first search
 * on the simple graph (a parallel pair of links is one neighbour entry, so
 * it is judged as one connection).  disc, low, iter, down and up are
 * scratch of n entries; down[q] and up[q] keep the two entries of q's tree
 * connection (in its parent's list, in its own), so that marking a bridge
 * costs O(1) and the search O(masses + connections), even at a mass with a
 * million neighbours.
 */
static void find_bridges(tf_graph *g, size_t *disc, size_t *low, size_t *iter, size_t *down,
                         size_t *up)
{
    size_t n = g->n, root, timer = 1, *parent = g->parent, *stack = g->queue;

    for (root = 0; root < n; root++)
        disc[root] = 0;
    for (root = 0; root < n; root++) {
        size_t top = 0;

        if (disc[root])
            continue;
        disc[root] = low[root] = timer++;
        parent[root] = TF_GRAPH_NONE;
        iter[root] = g->nstart[root];
        stack[top++] = root;
        while (top > 0) {
            size_t v = stack[top - 1];

            if (iter[v] < g->nstart[v + 1]) {
                size_t e = iter[v]++, q = g->nb[e];

                if (q == parent[v]) {
                    up[v] = e;
                    continue;
                }
                if (disc[q]) {
                    if (disc[q] < low[v])
                        low[v] = disc[q];
                } else {
                    parent[q] = v;
                    down[q] = e;
                    disc[q] = low[q] = timer++;
                    iter[q] = g->nstart[q];
                    stack[top++] = q;
                }
            } else {
                top--;
                if (parent[v] != TF_GRAPH_NONE) {
                    size_t pv = parent[v];

                    if (low[v] < low[pv])
                        low[pv] = low[v];
                    /* low[] of v is final here; the mark goes on both entries. */
                    if (low[v] > disc[pv]) {
                        g->bridge[down[v]] = 1;
                        g->bridge[up[v]] = 1;
                    }
                }
            }
        }
    }
}

/* Parts and bridges, with scratch of 5 n sizes and n bytes. */
static int analyse(tf_graph *g, const tf_graph_edge *edge, size_t n_edge)
{
    size_t n = g->n, *s = malloc(5 * (n ? n : 1) * sizeof *s), *spring_comp;
    unsigned char *grounded = malloc(n ? n : 1);

    if (s == NULL || grounded == NULL) {
        free(s);
        free(grounded);
        return TF_ENOMEM;
    }
    spring_comp = s + 3 * n;
    g->n_float = label_parts(g, edge, n_edge, 0, s, grounded, g->comp, g->float_part);
    g->n_spring = label_parts(g, edge, n_edge, 1, s, grounded, spring_comp, g->spring_part);
    find_bridges(g, s, s + n, s + 2 * n, s + 3 * n, s + 4 * n);
    free(s);
    free(grounded);
    return TF_OK;
}

int tf_graph_alloc(size_t n, const tf_graph_edge *edge, size_t n_edge, tf_graph **out, char *err)
{
    tf_graph *g;
    size_t i, *fill, m = n ? n : 1, ne = 2 * n_edge + 1;

    *out = NULL;
    for (i = 0; i < n_edge; i++)
        if (edge[i].a >= n || (edge[i].b >= n && edge[i].b != TF_GROUND) || edge[i].a == edge[i].b)
            return tf_status_set(err, TF_EINPUT, "edge %zu: ends %zu and %zu are not two masses", i,
                                 edge[i].a, edge[i].b);
    g = calloc(1, sizeof *g);
    fill = calloc(m, sizeof *fill);
    if (g != NULL) {
        g->n = n;
        g->link = malloc(ne * sizeof *g->link);
        g->lstart = calloc(n + 1, sizeof *g->lstart);
        g->nb = malloc(ne * sizeof *g->nb);
        g->nstart = malloc((n + 1) * sizeof *g->nstart);
        g->bridge = calloc(ne, 1);
        g->cut = calloc(ne, 1);
        g->comp = malloc(m * sizeof *g->comp);
        g->float_part = malloc(m * sizeof *g->float_part);
        g->spring_part = malloc(m * sizeof *g->spring_part);
        g->queue = malloc(m * sizeof *g->queue);
        g->parent = malloc(m * sizeof *g->parent);
    }
    if (g == NULL || fill == NULL || !g->link || !g->lstart || !g->nb || !g->nstart || !g->bridge ||
        !g->cut || !g->comp || !g->float_part || !g->spring_part || !g->queue || !g->parent) {
        free(fill);
        tf_graph_free(g);
        return tf_status_set(err, TF_ENOMEM, "out of memory for the graph of %zu masses", n);
    }
    build_links(g, edge, n_edge, fill);
    free(fill);
    build_neighbours(g);
    if (analyse(g, edge, n_edge) != TF_OK) {
        tf_graph_free(g);
        return tf_status_set(err, TF_ENOMEM, "out of memory for the graph of %zu masses", n);
    }
    *out = g;
    return TF_OK;
}

int tf_graph_from_model(const tf_model *m, tf_graph **out, char *err)
{
    tf_graph_edge *e = malloc((m->n_link ? m->n_link : 1) * sizeof *e);
    size_t i;
    int rc;

    *out = NULL;
    if (e == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for the graph of %zu links", m->n_link);
    for (i = 0; i < m->n_link; i++) {
        e[i].a = m->link[i].a;
        e[i].b = m->link[i].b;
        e[i].spring = m->link[i].k != 0.0;
    }
    rc = tf_graph_alloc(m->n_mass, e, m->n_link, out, err);
    free(e);
    return rc;
}

size_t tf_graph_size(const tf_graph *g)
{
    return g->n;
}

const tf_graph_link *tf_graph_links(const tf_graph *g, size_t v, size_t *count)
{
    *count = g->lstart[v + 1] - g->lstart[v];
    return g->link + g->lstart[v];
}

const size_t *tf_graph_neighbours(const tf_graph *g, size_t v, size_t *count)
{
    *count = g->nstart[v + 1] - g->nstart[v];
    return g->nb + g->nstart[v];
}

size_t tf_graph_floating_parts(const tf_graph *g, size_t *part)
{
    if (part != NULL)
        memcpy(part, g->float_part, g->n * sizeof *part);
    return g->n_float;
}

size_t tf_graph_spring_free_parts(const tf_graph *g, size_t *part)
{
    if (part != NULL)
        memcpy(part, g->spring_part, g->n * sizeof *part);
    return g->n_spring;
}

size_t tf_graph_reach(const tf_graph *g, size_t from, unsigned char *reach)
{
    size_t i, count = 0;

    for (i = 0; i < g->n; i++) {
        reach[i] = g->comp[i] == g->comp[from];
        count += reach[i];
    }
    return count;
}

/* The index of v in u's neighbour list, or TF_GRAPH_NONE. */
static size_t entry(const tf_graph *g, size_t u, size_t v)
{
    size_t e;

    for (e = g->nstart[u]; e < g->nstart[u + 1]; e++)
        if (g->nb[e] == v)
            return e;
    return TF_GRAPH_NONE;
}

int tf_graph_is_bridge(const tf_graph *g, size_t u, size_t v)
{
    size_t e = entry(g, u, v);

    return e != TF_GRAPH_NONE && g->bridge[e];
}

/* Labels with lab the masses reached from s without crossing a cut connection. */
static void label_block(tf_graph *g, size_t s, size_t lab, size_t *block)
{
    size_t head = 0, tail = 0, e;

    block[s] = lab;
    g->queue[tail++] = s;
    while (head < tail) {
        size_t v = g->queue[head++];

        for (e = g->nstart[v]; e < g->nstart[v + 1]; e++) {
            size_t q = g->nb[e];

            if (block[q] != TF_GRAPH_NONE || g->cut[e])
                continue;
            block[q] = lab;
            g->queue[tail++] = q;
        }
    }
}

/* Marks (or clears) the cut flag of both entries of connection (u, v). */
static void set_cut(tf_graph *g, size_t u, size_t v, unsigned char on)
{
    g->cut[entry(g, u, v)] = on;
    g->cut[entry(g, v, u)] = on;
}

size_t tf_graph_separating(tf_graph *g, size_t from, size_t to, size_t *near_to, size_t *near_from,
                           size_t *block)
{
    size_t n = g->n, head = 0, tail = 0, nb = 0, v, e, b;

    /* A breadth-first path from `from`: parent[] leads from any reached
     * mass back to it.  Every bridge that separates the two lies on it. */
    for (v = 0; v < n; v++)
        block[v] = TF_GRAPH_NONE;
    block[from] = 0;
    g->parent[from] = TF_GRAPH_NONE;
    g->queue[tail++] = from;
    while (head < tail) {
        v = g->queue[head++];
        for (e = g->nstart[v]; e < g->nstart[v + 1]; e++)
            if (block[g->nb[e]] == TF_GRAPH_NONE) {
                block[g->nb[e]] = 0;
                g->parent[g->nb[e]] = v;
                g->queue[tail++] = g->nb[e];
            }
    }
    if (block[to] == TF_GRAPH_NONE)
        return TF_GRAPH_NONE;
    for (v = to; v != from; v = g->parent[v])
        if (tf_graph_is_bridge(g, g->parent[v], v)) {
            near_to[nb] = v;
            near_from[nb++] = g->parent[v];
        }
    for (b = 0; b < nb; b++)
        set_cut(g, near_to[b], near_from[b], 1);
    for (v = 0; v < n; v++)
        block[v] = TF_GRAPH_NONE;
    for (b = 0; b <= nb; b++)
        label_block(g, b == 0 ? to : near_from[b - 1], b, block);
    for (b = 0; b < nb; b++)
        set_cut(g, near_to[b], near_from[b], 0);
    return nb;
}

/*
 * The model-level questions, asked of every model the command line reads
 * (up to TF_MAX_MASSES masses and TF_MAX_LINKS links), are answered by a
 * union-find of the links alone: O((masses + links) alpha) time and one
 * size and one byte a mass, where the whole graph would cost some 50 bytes
 * a link.  They agree with the graph's answers (tests/test_graph.c).
 */
typedef struct {
    size_t *up;            /* parent, a root points to itself */
    unsigned char *rank;   /* upper bound on the height of a root's tree */
    unsigned char *ground; /* per root: the set has a link to ground */
} model_sets;

static size_t set_find(size_t *up, size_t x)
{
    while (up[x] != x) {
        up[x] = up[up[x]]; /* path halving */
        x = up[x];
    }
    return x;
}

/* The sets of masses joined by links (springs only, or every link). */
static int model_sets_build(const tf_model *m, int springs_only, model_sets *s)
{
    size_t n = m->n_mass, i;

    s->up = malloc((n ? n : 1) * sizeof *s->up);
    s->rank = calloc(n ? n : 1, 1);
    s->ground = calloc(n ? n : 1, 1);
    if (s->up == NULL || s->rank == NULL || s->ground == NULL)
        return TF_ENOMEM;
    for (i = 0; i < n; i++)
        s->up[i] = i;
    for (i = 0; i < m->n_link; i++) {
        const tf_link *l = &m->link[i];
        size_t a, b;

        if (springs_only && l->k == 0.0)
            continue;
        if (l->b == TF_GROUND)
            continue;
        a = set_find(s->up, l->a);
        b = set_find(s->up, l->b);
        if (a == b)
            continue;
        /* Union by rank keeps every tree O(log n) high. */
        if (s->rank[a] < s->rank[b]) {
            size_t t = a;

            a = b;
            b = t;
        }
        s->up[b] = a;
        if (s->rank[a] == s->rank[b])
            s->rank[a]++;
    }
    for (i = 0; i < m->n_link; i++)
        if ((!springs_only || m->link[i].k != 0.0) && m->link[i].b == TF_GROUND)
            s->ground[set_find(s->up, m->link[i].a)] = 1;
    return TF_OK;
}

static void model_sets_free(model_sets *s)
{
    free(s->up);
    free(s->rank);
    free(s->ground);
}

/* The sets without a link to ground; 0 when out of memory. */
static size_t ungrounded_sets(const tf_model *m, int springs_only)
{
    model_sets s;
    size_t i, count = 0;

    if (model_sets_build(m, springs_only, &s) == TF_OK)
        for (i = 0; i < m->n_mass; i++)
            count += s.up[i] == i && !s.ground[i];
    model_sets_free(&s);
    return count;
}

size_t tf_model_floating_parts(const tf_model *m)
{
    return ungrounded_sets(m, 0);
}

size_t tf_model_spring_free_parts(const tf_model *m)
{
    return ungrounded_sets(m, 1);
}

int tf_model_reach(const tf_model *m, size_t from, unsigned char *reach)
{
    model_sets s;
    size_t i, r;
    int rc;

    memset(reach, 0, m->n_mass);
    reach[from] = 1;
    rc = model_sets_build(m, 0, &s);
    if (rc == TF_OK) {
        r = set_find(s.up, from);
        for (i = 0; i < m->n_mass; i++)
            reach[i] = set_find(s.up, i) == r;
    }
    model_sets_free(&s);
    return rc;
}
