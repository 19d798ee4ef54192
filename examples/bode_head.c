/* bode_head.c: the head's Bode gain and phase at a few frequencies, through libtfgen's public API.
 *
 * Build against an installed libtfgen:
 *   cc bode_head.c $(pkg-config --cflags --libs tfgen) -o bode_head
 *
 * It loads the seated human body that is built into the library, forms the
 * state space with the head as the one output, and evaluates the head's
 * displacement per unit seat force, H(jw) = c (jwI - A)^-1 b in m/N, by the
 * Hessenberg solve.  The output is the gain in dB and the phase in degrees
 * on the same branch as tfgen --bode prints it.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <tfgen.h>

/* The frequencies printed, in Hz: below, at and above the body's main resonances. */
static const double freq_hz[] = {0.5, 2.0, 5.0, 10.0, 50.0};

/* The phase is continued along a log-spaced path from PATH_FMIN up to each
 * frequency, PATH_POINTS points a decade: the paper's body is heavily damped
 * (every pole has a damping ratio above 0.4), so the phase moves far less
 * than 180 degrees between neighbours and the unwrapped curve is exact. */
#define PATH_FMIN   0.01
#define PI          3.14159265358979323846 /* M_PI is not in strict C11 */
#define PATH_POINTS 100

static int head_phase(tf_freqresp *w, size_t n_zero_poles, double f_hz, double *phase, char *err);

int main(void)
{
    char err[TF_ERRLEN];
    tf_model *m = NULL;
    tf_ss *ss = NULL;
    tf_freqresp *w = NULL;
    size_t head;
    int status = EXIT_FAILURE;

    if (tf_model_builtin(&m, err) != TF_OK)
        goto done;
    if (tf_model_find_mass(m, "head", &head) != TF_OK) {
        snprintf(err, sizeof err, "the built-in model has no mass 'head'");
        goto done;
    }
    if (tf_ss_build(m, &head, 1, &ss, err) != TF_OK)
        goto done;
    if (tf_freqresp_alloc(ss, TF_FREQ_HESS, &w, err) != TF_OK)
        goto done;

    printf("# head displacement per seat force (m/N) of the built-in model\n");
    printf("#  freq_hz      head_mag_db   head_phase_deg\n");
    for (size_t i = 0; i < sizeof freq_hz / sizeof freq_hz[0]; i++) {
        double complex h;
        double phase;
        if (tf_freqresp_eval(w, 2.0 * PI * freq_hz[i], &h, err) != TF_OK)
            goto done;
        if (head_phase(w, ss->n_zero_poles, freq_hz[i], &phase, err) != TF_OK)
            goto done;
        printf("%10g %16.9f %16.9f\n", freq_hz[i], tf_freqresp_db(h), phase);
    }
    status = EXIT_SUCCESS;
done:
    if (status != EXIT_SUCCESS)
        fprintf(stderr, "bode_head: %s\n", err);
    tf_freqresp_free(w);
    tf_ss_free(ss);
    tf_model_free(m);
    return status;
}

/*
 * The continuous phase at f_hz (degrees).  Below the lowest resonance a
 * displacement response with n_zero_poles poles at s = 0 and a positive
 * static compliance behaves like k / s^n_zero_poles with k > 0, so its
 * phase tends to -90 n_zero_poles degrees (-180 for the free-floating body).
 * The path from PATH_FMIN is unwrapped and put on the branch that starts
 * nearest that asymptote.
 */
static int head_phase(tf_freqresp *w, size_t n_zero_poles, double f_hz, double *phase, char *err)
{
    size_t n = (size_t)ceil(PATH_POINTS * log10(f_hz / PATH_FMIN)) + 2;
    double *f = malloc(n * sizeof *f);
    double *ph = malloc(n * sizeof *ph);
    int rc = TF_OK;

    *phase = NAN;
    if (f == NULL || ph == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    rc = tf_freqresp_grid(PATH_FMIN, f_hz, n, f, err);
    if (rc != TF_OK)
        goto done;
    for (size_t i = 0; i < n; i++) {
        double complex h;
        rc = tf_freqresp_eval(w, 2.0 * PI * f[i], &h, err);
        if (rc != TF_OK)
            goto done;
        ph[i] = carg(h) * (180.0 / PI);
    }
    tf_freqresp_unwrap(ph, NULL, n);
    double asymptote = -90.0 * (double)n_zero_poles;
    double turns = round((asymptote - ph[0]) / 360.0);
    *phase = ph[n - 1] + 360.0 * turns;
done:
    free(f);
    free(ph);
    return rc;
}
