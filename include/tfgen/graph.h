/* graph.h: the link graph of a model: incidences, parts, reach and bridges, computed once. */
#ifndef TFGEN_GRAPH_H
#define TFGEN_GRAPH_H

#include <stddef.h>

#include "tfgen/model.h"

/*
 * The nodes are the masses 0..n-1; an edge joins two masses or a mass and
 * ground (TF_GROUND).  Everything a user of the topology asks (the parts
 * that give rigid-body modes, which masses a force reaches, the links of a
 * mass in a fixed order, the bridges between two masses) is computed here,
 * from one edge list, so that the answers agree with each other.
 *
 * Two readings of "joined" are used, each where its mathematics needs it:
 * parts and reach count every edge; neighbours and bridges are those of the
 * simple graph of masses, where parallel links between one pair of masses
 * are one connection (their impedances c s + k add, and cutting one of them
 * separates nothing).
 */

#define TF_GRAPH_NONE ((size_t)-1) /* "no part", "no block", "not reached" */

/* One edge: masses a and b (b may be TF_GROUND, a never is), and whether it
 * carries a spring (k > 0; an edge without one is a damper alone). */
typedef struct {
    size_t a, b;
    int spring;
} tf_graph_edge;

/* One end of an edge seen from a mass: the mass at the other end
 * (TF_GROUND for an edge to ground) and the edge's index in the list the
 * graph was built from (for a model: the link's index). */
typedef struct {
    size_t other, edge;
} tf_graph_link;

typedef struct tf_graph tf_graph;

/* Builds the graph of n masses and the n_edge edges edge[] (copied; an end
 * beyond n - 1 other than TF_GROUND, or an edge from a mass to itself, is
 * TF_EINPUT).  *out is new; free it with tf_graph_free. */
int tf_graph_alloc(size_t n, const tf_graph_edge *edge, size_t n_edge, tf_graph **out, char *err);

/* The graph of a model's links: edge i is link i, spring when k > 0. */
int tf_graph_from_model(const tf_model *m, tf_graph **out, char *err);

/* Frees a graph; NULL is a no-op. */
void tf_graph_free(tf_graph *g);

/* The number of masses. */
size_t tf_graph_size(const tf_graph *g);

/* The edges at mass v, grouped by the mass at the other end in increasing
 * number (ground last), in edge order within a group; *count of them.  The
 * array belongs to g. */
const tf_graph_link *tf_graph_links(const tf_graph *g, size_t v, size_t *count);

/* The distinct masses joined to mass v by an edge, in increasing number
 * (ground is not a neighbour); *count of them.  The array belongs to g. */
const size_t *tf_graph_neighbours(const tf_graph *g, size_t v, size_t *count);

/*
 * Floating parts: the connected components (every edge) with no edge to
 * ground; each gives a rigid-body mode, an exact double eigenvalue 0 of the
 * state matrix.  Spring-free parts: the components of the springs alone
 * with no spring to ground; each gives one eigenvalue 0.  Both return the
 * count and, when part is not NULL, label every mass in part[0..n): 0..count-1
 * in the order of each part's first mass, TF_GRAPH_NONE for a mass in a
 * grounded component.
 */
size_t tf_graph_floating_parts(const tf_graph *g, size_t *part);
size_t tf_graph_spring_free_parts(const tf_graph *g, size_t *part);

/* Marks in reach[0..n) (1 or 0) the masses joined to mass from by a path of
 * edges between masses (an edge to ground joins nothing); returns how many. */
size_t tf_graph_reach(const tf_graph *g, size_t from, unsigned char *reach);

/* Whether masses u and v are joined and every path between them crosses
 * their connection (Tarjan's bridges, found once for the whole graph). */
int tf_graph_is_bridge(const tf_graph *g, size_t u, size_t v);

/*
 * The bridges that separate mass from from mass to: those every path from
 * one to the other crosses.  Returns their number nb (TF_GRAPH_NONE when to
 * is not joined to from) and writes each as near_to[i], near_from[i] (its
 * end on to's side and on from's side), i = 0..nb-1 in order from to
 * toward from (each array needs room for n - 1).  Cutting them leaves nb + 1
 * blocks: block[v] (n entries) is the block of mass v, 0 for the one that
 * holds to up to nb for the one that holds from, TF_GRAPH_NONE for a mass
 * not joined to from.  Uses scratch inside g, so one graph serves one call
 * at a time.
 */
size_t tf_graph_separating(tf_graph *g, size_t from, size_t to, size_t *near_to, size_t *near_from,
                           size_t *block);

#endif
