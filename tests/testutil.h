/* testutil.h: helpers shared by the cmocka unit tests. */
#ifndef TFGEN_TESTUTIL_H
#define TFGEN_TESTUTIL_H

#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "tfgen/model.h"
#include "tfgen/status.h"

/* Fails the test, printing both values, unless |got - want| <= rtol |want|. */
#define assert_rel(got, want, rtol) assert_rel_((got), (want), (rtol), __FILE__, __LINE__)

static inline void assert_rel_(double got, double want, double rtol, const char *file, int line)
{
    if (!(fabs(got - want) <= rtol * fabs(want))) {
        print_error("%s:%d: got %.17g, want %.17g (relative error %.3g > %.3g)\n", file, line, got,
                    want, fabs(got - want) / fabs(want), rtol);
        _fail(file, line);
    }
}

/* Fails the test, printing both values, unless |got - want| <= atol (for
 * values such as phases, where 0 is an ordinary answer). */
#define assert_abs(got, want, atol) assert_abs_((got), (want), (atol), __FILE__, __LINE__)

static inline void assert_abs_(double got, double want, double atol, const char *file, int line)
{
    if (!(fabs(got - want) <= atol)) {
        print_error("%s:%d: got %.17g, want %.17g (error %.3g > %.3g)\n", file, line, got, want,
                    fabs(got - want), atol);
        _fail(file, line);
    }
}

/* The same for complex values, relative to |want|. */
#define assert_crel(got, want, rtol) assert_crel_((got), (want), (rtol), __FILE__, __LINE__)

static inline void assert_crel_(double complex got, double complex want, double rtol,
                                const char *file, int line)
{
    if (!(cabs(got - want) <= rtol * cabs(want))) {
        print_error("%s:%d: got %.17g%+.17gi, want %.17g%+.17gi (relative error %.3g > %.3g)\n",
                    file, line, creal(got), cimag(got), creal(want), cimag(want),
                    cabs(got - want) / cabs(want), rtol);
        _fail(file, line);
    }
}

/* Parses a model held in a string; fails the test if it does not parse. */
static inline tf_model *parse_model(const char *text)
{
    tf_model *m = NULL;
    char err[TF_ERRLEN] = "";
    int rc = tf_model_parse(text, strlen(text), "test.model", &m, err);

    if (rc != TF_OK)
        print_error("model did not parse: %s\n", err);
    assert_int_equal(rc, TF_OK);
    return m;
}

#endif
