/* zpk_roots.c: the order of roots, exact conjugate pairs, and clusters of multiple roots. */
#include "tfgen/status.h"
#include "numeric/zpk_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

static int cmp_root(const void *pa, const void *pb)
{
    double complex a = *(const double complex *)pa, b = *(const double complex *)pb;
    double ma = cabs(a), mb = cabs(b);

    if (ma != mb)
        return ma < mb ? -1 : 1;
    if (cimag(a) != cimag(b))
        return cimag(a) > cimag(b) ? -1 : 1;
    if (creal(a) != creal(b))
        return creal(a) < creal(b) ? -1 : 1;
    return 0;
}

void tf_zpk_sort_roots(double complex *r, size_t n)
{
    qsort(r, n, sizeof *r, cmp_root);
}

/*
 * A root of multiplicity m is perturbed by rounding to a ring of radius
 * about |z| (kappa eps)^(1/m) (1.2e-4 |z| for m = 4), while the mean of the
 * ring stays accurate to about kappa eps.  Multiple zeros are common in
 * mechanical models: every link with the same k/c on every path from the
 * force to the output gives a factor (c s + k), so the paper's head has a
 * fourfold zero at -5364/365.1.  A group of m roots whose spread about
 * their mean is below TF_CLUSTER_FACTOR |mean| eps^(1/m) is not resolved by
 * double precision at all; it is reported as its mean, m times, which is
 * exact for a multiple root and within the (smaller) true spread otherwise.
 * The factor 10 allows for a modest condition number kappa; a genuine pair
 * of zeros is merged only when closer than 1.5e-7 of its modulus, where
 * rounding alone would move each of them by more than that distance.
 */
#define TF_CLUSTER_FACTOR 10.0

/* The widest group that is looked for: beyond 8 coincident roots the ring
 * radius eps^(1/8) = 1e-2 no longer separates clusters from neighbours. */
#define TF_CLUSTER_MAX 8

void tf_zpk_merge_clusters(double complex *r, size_t n)
{
    size_t i, j, idx[TF_CLUSTER_MAX];
    unsigned char *done = calloc(n ? n : 1, 1);

    if (done == NULL)
        return; /* the roots stay as computed: correct, only less accurate */
    for (i = 0; i < n; i++) {
        double complex mean;
        double spread = 0.0,
               radius = cabs(r[i]) * TF_CLUSTER_FACTOR * pow(DBL_EPSILON, 1.0 / TF_CLUSTER_MAX);
        size_t m = 0, up = 0, down = 0, g;

        if (done[i] || r[i] == 0.0)
            continue;
        for (j = i; j < n && m < TF_CLUSTER_MAX; j++)
            if (!done[j] && cabs(r[j] - r[i]) <= radius)
                idx[m++] = j;
        /* Shrink the candidate group until its spread fits its size. */
        while (m >= 2) {
            double sre = 0.0, sim = 0.0;

            for (g = 0; g < m; g++) {
                sre += creal(r[idx[g]]);
                sim += cimag(r[idx[g]]);
            }
            mean = CMPLX(sre / (double)m, sim / (double)m);
            spread = 0.0;
            for (g = 0; g < m; g++)
                spread = fmax(spread, cabs(r[idx[g]] - mean));
            if (spread <= TF_CLUSTER_FACTOR * cabs(mean) * pow(DBL_EPSILON, 1.0 / (double)m))
                break;
            /* Drop the member farthest from r[i]. */
            {
                size_t far = 1;

                for (g = 2; g < m; g++)
                    if (cabs(r[idx[g]] - r[i]) > cabs(r[idx[far]] - r[i]))
                        far = g;
                m--;
                idx[far] = idx[m];
            }
        }
        if (m < 2) {
            done[i] = 1;
            continue;
        }
        for (g = 0; g < m; g++) {
            up += cimag(r[idx[g]]) > 0.0;
            down += cimag(r[idx[g]]) < 0.0;
        }
        /* A group closed under conjugation has a real mean. */
        if (up == down)
            mean = creal(mean);
        for (g = 0; g < m; g++) {
            r[idx[g]] = mean;
            done[idx[g]] = 1;
        }
    }
    free(done);
}

/* Makes each root with a positive imaginary part and its partner (the
 * nearest root to its conjugate) exact conjugates. */
void tf_zpk_exact_conjugates(double complex *r, size_t n)
{
    size_t i, j, best;

    for (i = 0; i < n; i++) {
        double bd = INFINITY;

        if (cimag(r[i]) <= 0.0)
            continue;
        best = n;
        for (j = 0; j < n; j++)
            if (cimag(r[j]) < 0.0 && cabs(r[j] - conj(r[i])) < bd) {
                bd = cabs(r[j] - conj(r[i]));
                best = j;
            }
        if (best < n)
            r[best] = conj(r[i]);
    }
}
