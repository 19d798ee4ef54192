/* test_num17.c: tf_report_num17 against snprintf("%.17g") on millions of doubles of every kind. */
#include "testutil.h"

#include "tfgen/report.h"

#include <float.h>
#include <stdlib.h>
#include <time.h>

/* xorshift64*: a fixed sequence, so that a failure repeats. */
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;

static uint64_t rng(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * 2685821657736338717ull;
}

static double from_bits(uint64_t b)
{
    double v;

    memcpy(&v, &b, sizeof v);
    return v;
}

static unsigned long checked;

static void check(double v)
{
    char got[32], want[32];
    int n = tf_report_num17(got, v);

    snprintf(want, sizeof want, "%.17g", v);
    if (strcmp(got, want) != 0 || n != (int)strlen(want)) {
        print_error("num17(%a): got '%s' (%d), want '%s'\n", v, got, n, want);
        fail();
    }
    checked++;
}

/* Every bit pattern is as likely: all exponents, subnormals, inf, nan. */
static void test_random_bits(void **state)
{
    long i;

    (void)state;
    for (i = 0; i < 2000000; i++)
        check(from_bits(rng()));
}

/* Values as tfgen prints them: gains in dB, phases, frequencies. */
static void test_random_ranges(void **state)
{
    long i;

    (void)state;
    for (i = 0; i < 1000000; i++) {
        double u = (double)(rng() >> 11) * 0x1p-53;
        int x = (int)(rng() % 90) - 45;

        check((i & 1 ? -1.0 : 1.0) * u * pow(10.0, x));
    }
}

/* Powers of ten and their neighbours (where X is decided), and every
 * power of two (the exponent's ends, the subnormals). */
static void test_powers(void **state)
{
    char text[32];
    int x;

    (void)state;
    for (x = -325; x <= 308; x++) {
        double v;

        snprintf(text, sizeof text, "1e%d", x);
        v = strtod(text, NULL);
        check(v);
        check(-v);
        check(nextafter(v, 0.0));
        check(nextafter(v, HUGE_VAL));
        check(v * 9.999999999999999);
        check(v * 0.99999999999999999);
    }
    for (x = -1074; x <= 1023; x++)
        check(ldexp(1.0, x));
    check(DBL_MIN);
    check(DBL_MAX);
    check(DBL_TRUE_MIN);
    check(0.0);
    check(-0.0);
    check(HUGE_VAL);
    check(-HUGE_VAL);
    check(NAN);
    check(-NAN);
}

/* Integers, small and beyond 2^53. */
static void test_integers(void **state)
{
    long i;

    (void)state;
    for (i = -100000; i <= 100000; i++)
        check((double)i);
    for (i = 0; i < 300000; i++)
        check((double)(rng() >> (rng() % 64)));
}

/* Exact ties at the 17th digit: m / 2^j has a decimal expansion ending in
 * 5, so with 18 significant digits it lies halfway between two 17-digit
 * neighbours and must be rounded to even. */
static void test_ties(void **state)
{
    long i;

    (void)state;
    for (i = 0; i < 1000000; i++) {
        int j = (int)(rng() % 64), bitsm = (int)(1 + rng() % 53);
        uint64_t m = (rng() >> (64 - bitsm)) | 1u;

        check(ldexp((double)m, -j));
        check(ldexp((double)m, (int)(rng() % 40)));
    }
}

/*
 * The 16 digits after the first are made eight at a time (SSE2 lanes or
 * the scalar fallback), each 8-digit half split into two of 4 digits: the
 * decimals whose 17 digits put every digit at every place, and whose
 * halves and quarters sit at their ends (0, 1, 9999, 10^4, 10^k - 1,
 * 10^k, 99999999), written as a user would and read with strtod, at
 * exponents from 1e-30 to 1e30 (both layouts of printf's %g).
 */
static void test_digit_places(void **state)
{
    static const unsigned long long ends[] = {
        0ull,       1ull,       9ull,        10ull,       99ull,       100ull,     999ull,
        1000ull,    9999ull,    10000ull,    10001ull,    99999ull,    100000ull,  999999ull,
        1000000ull, 9999999ull, 10000000ull, 99999999ull, 12345678ull, 87654321ull};
    const size_t nends = sizeof ends / sizeof ends[0];
    char text[64], digits[18];
    size_t i, j;
    int place, dig, x;

    (void)state;
    for (place = 0; place < 17; place++)
        for (dig = 0; dig <= 9; dig++)
            for (x = -30; x <= 30; x += 3) {
                for (i = 0; i < 17; i++)
                    digits[i] = (char)('0' + rng() % 10);
                if (digits[0] == '0')
                    digits[0] = '1';
                digits[place] = (char)('0' + (place == 0 && dig == 0 ? 1 : dig));
                digits[17] = '\0';
                snprintf(text, sizeof text, "%c.%se%d", digits[0], digits + 1, x);
                check(strtod(text, NULL));
                check(-strtod(text, NULL));
            }
    for (i = 0; i < nends; i++)
        for (j = 0; j < nends; j++)
            for (x = -30; x <= 30; x++) {
                snprintf(text, sizeof text, "%zu.%08llu%08llue%d", 1 + (i + j + (size_t)x + 30) % 9,
                         ends[i], ends[j], x);
                check(strtod(text, NULL));
            }
}

/* Short decimals as users write them (0.1, 2.5e-3, 17250). */
static void test_decimals(void **state)
{
    char text[64];
    long i;

    (void)state;
    for (i = 0; i < 500000; i++) {
        snprintf(text, sizeof text, "%llue%d", (unsigned long long)(rng() % 100000000000ull),
                 (int)(rng() % 60) - 30);
        check(strtod(text, NULL));
    }
    printf("# %lu doubles compared with snprintf\n", checked);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_bits), cmocka_unit_test(test_random_ranges),
        cmocka_unit_test(test_powers),      cmocka_unit_test(test_integers),
        cmocka_unit_test(test_ties),        cmocka_unit_test(test_digit_places),
        cmocka_unit_test(test_decimals),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
