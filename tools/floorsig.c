/* floorsig.c: a synthetic floor-acceleration record from a PSD file and a seed (harmonic
 * synthesis). */

/*
 * Writes to stdout a two-column signal (t_s, acceleration in m/s^2), with
 * one header line, sampled at RATE Hz for DURATION s:
 *
 *   a(t) = sum_k sqrt(2 S(f_k) df) cos(2 pi f_k t + phi_k),  f_k = k df,
 *   df = 1 / DURATION,
 *
 * over the k with f_k inside the PSD's range and below RATE/2, S the PSD
 * of the file (straight lines on log-log axes, tfgen's reading of it) and
 * phi_k uniform in [0, 2 pi) from the splitmix64 generator started at
 * SEED.  Over the whole record the components are orthogonal, so the
 * record's mean square (trapezoidal rule) is sum_k S(f_k) df, the
 * spectrum's mean square to the resolution df.
 *
 * data/floor-signal.tsv was made with
 *
 *   make
 *   cc -std=c11 -D_DEFAULT_SOURCE -O2 -Iinclude tools/floorsig.c build/libtfgen.a \
 *       -llapacke -lopenblas -lm -o build/floorsig
 *   build/floorsig data/floor-test.psd 8 500 2631 > data/floor-signal.tsv
 */
#include "tfgen/series.h"
#include "tfgen/spectrum.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);

    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

int main(int argc, char **argv)
{
    tf_series *s = NULL;
    tf_psd *p = NULL;
    char err[TF_ERRLEN];
    double T, rate, df, *amp, *ph;
    unsigned long long seed;
    size_t nk, k, ns, i;

    if (argc != 5) {
        fprintf(stderr, "usage: floorsig PSD-FILE DURATION-S RATE-HZ SEED\n");
        return 2;
    }
    T = strtod(argv[2], NULL);
    rate = strtod(argv[3], NULL);
    seed = strtoull(argv[4], NULL, 10);
    if (!(T > 0.0 && rate > 0.0)) {
        fprintf(stderr, "floorsig: duration and rate must be > 0\n");
        return 2;
    }
    if (tf_series_read(argv[1], NULL, TF_SERIES_PSD, &s, err) != TF_OK ||
        tf_psd_alloc(s->x, s->y, s->n, &p, err) != TF_OK) {
        fprintf(stderr, "floorsig: %s\n", err);
        return 2;
    }
    df = 1.0 / T;
    nk = (size_t)floor(0.5 * rate / df);
    amp = calloc(nk + 1, sizeof *amp);
    ph = calloc(nk + 1, sizeof *ph);
    if (amp == NULL || ph == NULL)
        return 2;
    {
        uint64_t st = seed;

        for (k = 1; k <= nk; k++) {
            double f = df * (double)k;

            amp[k] = sqrt(2.0 * tf_psd_eval(p, f) * df);
            /* 53 random bits for every k, used or not, so the phases do not
             * depend on the spectrum's range. */
            ph[k] = 2.0 * M_PI * (double)(splitmix64(&st) >> 11) / 9007199254740992.0;
        }
    }
    printf("t_s\tacc_m_s2 (synthetic, tools/floorsig.c: spectrum data/floor-test.psd, %g s at "
           "%g Hz, seed %llu)\n",
           T, rate, seed);
    ns = (size_t)floor(T * rate + 0.5) + 1;
    for (i = 0; i < ns; i++) {
        double t = (double)i / rate, a = 0.0;

        for (k = 1; k <= nk; k++)
            if (amp[k] > 0.0)
                a += amp[k] * cos(2.0 * M_PI * fmod(df * (double)k * t, 1.0) + ph[k]);
        printf("%.3f\t%.9e\n", t, a);
    }
    free(amp);
    free(ph);
    tf_psd_free(p);
    tf_series_free(s);
    return 0;
}
