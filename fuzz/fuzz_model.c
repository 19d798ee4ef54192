/* fuzz_model.c: libFuzzer target for the netlist parser and everything built from a parsed model.
 */
#include "tfgen/fastresp.h"
#include "tfgen/freqresp.h"
#include "tfgen/model.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>

/* Above this many masses only the parser and the assembly run: the dense
 * eigenvalue problems would slow the fuzzer to a crawl without covering
 * any other code. */
#define FUZZ_DENSE_MASSES 24

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A response that a path returns with TF_OK must be finite: tfgen never
 * prints nan or inf.  Abort (a crash to libFuzzer) otherwise. */
static void check_finite(const double complex *h, size_t p)
{
    size_t k;

    for (k = 0; k < p; k++)
        if (!isfinite(creal(h[k])) || !isfinite(cimag(h[k])))
            abort();
}

/*
 * The input is a model file.  A first line "#set ASSIGNMENT" (a comment to
 * the parser) is also applied with tf_model_set, so that the override
 * syntax is fuzzed on models that parse.  A model that parses is assembled
 * (tf_ss_build), and a small one is also put through the Hessenberg
 * frequency response, the factored fast path and the zpk build, whose
 * errors are all legitimate outcomes: the target looks for crashes, leaks,
 * undefined behaviour and non-finite responses reported as success.
 */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *text = (const char *)data;
    char err[TF_ERRLEN], assign[256];
    tf_model *m = NULL, *copy = NULL;
    tf_ss *ss = NULL;
    tf_freqresp *fr = NULL;
    tf_zpk *z = NULL;
    tf_fastresp *fast = NULL;
    double complex h[TF_DENSE_MAX_MASSES]; /* tf_ss_build refuses more masses */
    size_t i;

    if (tf_model_parse(text, size, "fuzz.model", &m, err) != TF_OK)
        return 0;
    if (size > 5 && memcmp(text, "#set ", 5) == 0) {
        const char *nl = memchr(text + 5, '\n', size - 5);
        size_t len = nl ? (size_t)(nl - (text + 5)) : size - 5;

        if (len < sizeof assign) {
            memcpy(assign, text + 5, len);
            assign[len] = '\0';
            (void)tf_model_set(m, assign, err);
        }
    }
    copy = tf_model_copy(m);
    (void)tf_model_floating_parts(m);
    (void)tf_model_spring_free_parts(m);
    if (tf_ss_build(m, m->output, m->n_output, &ss, err) != TF_OK)
        goto done;
    if (m->n_mass > FUZZ_DENSE_MASSES)
        goto done;
    if (tf_freqresp_alloc(ss, TF_FREQ_HESS, &fr, err) == TF_OK) {
        static const double omega[] = {1e-3, 0.7, 6.283185307179586, 100.0, 1e5};

        for (i = 0; i < sizeof omega / sizeof omega[0]; i++)
            if (tf_freqresp_eval(fr, omega[i], h, err) == TF_OK)
                check_finite(h, ss->p);
    }
    if (tf_fastresp_alloc(ss, 0.01, 1e4, &fast, err) == TF_OK) {
        static const double omega[] = {0.01, 0.5, 3.0, 42.0, 1e4, 1e7};

        for (i = 0; i < sizeof omega / sizeof omega[0]; i++)
            if (tf_fastresp_eval(fast, omega[i], h, err) == TF_OK)
                check_finite(h, ss->p);
    }
    if (tf_zpk_build(ss, TF_DISP, &z, err) == TF_OK) {
        for (i = 0; i < z->p; i++) {
            (void)tf_zpk_eval(z, i, 3.7);
            (void)tf_zpk_phase(z, i, 3.7);
        }
    }
done:
    tf_fastresp_free(fast);
    tf_zpk_free(z);
    tf_freqresp_free(fr);
    tf_ss_free(ss);
    tf_model_free(copy);
    tf_model_free(m);
    return 0;
}
