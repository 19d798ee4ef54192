/* ldl.h: complex symmetric L D L' factors without pivoting, for the sparse solve's frequencies. */
#ifndef TFGEN_NUMERIC_LDL_H
#define TFGEN_NUMERIC_LDL_H

#include <stddef.h>

#include <SuiteSparse_config.h>

/*
 * A = L D L' (plain transpose: A = K - w^2 M + jw B and s^2 M + s B + K
 * are complex symmetric, not Hermitian) in the order A is given, with no
 * pivot search.  L's pattern does not depend on the numbers: the
 * elimination tree gives it once (row k reaches the columns on the tree's
 * paths from A's entries above the diagonal, Liu 1986), and with it the
 * fixed list of updates a right-looking elimination makes, so that a
 * frequency's factorisation is that list run on new numbers, with no
 * search and no branch.  Half the work and memory of an LU, and no choice
 * a frequency's factors inherit from another's.
 *
 * Without pivots nothing bounds the growth of L and D: a pivot near 0
 * (a mass whose own diagonal k - w^2 m + jw c vanishes where its
 * neighbours are not yet eliminated) spoils the solve.  So the caller
 * judges every solve by its backward error (sparse.c) and factors with
 * pivoting where it is too large; an exactly zero or non-finite pivot is
 * refused here.
 */

typedef SuiteSparse_long tf_ldl_idx;

typedef struct tf_ldl tf_ldl;

/*
 * The symbolic factorisation of the n x n symmetric pattern ap, ai
 * (compressed columns, both triangles, rows sorted within each column,
 * every diagonal present; the factors keep no pointer to them).  Returns
 * 0 with *out new; 1 when the elimination would take more than
 * max_updates updates (fill that a list of fixed updates should not
 * hold: the caller factors otherwise); -1 when out of memory.
 */
int tf_ldl_analyze(size_t n, const tf_ldl_idx *ap, const tf_ldl_idx *ai, size_t max_updates,
                   tf_ldl **out);

/* Frees f; NULL is a no-op. */
void tf_ldl_free(tf_ldl *f);

/* Nonzeros of L below its diagonal. */
size_t tf_ldl_nnz(const tf_ldl *f);

/*
 * The numeric factors of A (values ax, (re, im) pairs at the pattern's
 * positions).  Returns 0, or -1 at a pivot that is 0 or not finite (the
 * factors are then unusable).
 */
int tf_ldl_factor(tf_ldl *f, const double *ax);

/* Solves A x = b for nrhs right-hand sides, each n (re, im) pairs, in
 * place, with the latest factors. */
void tf_ldl_solve(const tf_ldl *f, double *x, size_t nrhs);

#endif
