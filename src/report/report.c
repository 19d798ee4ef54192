/* report.c: streamed tables in text, tsv, csv and json. */
#include "tfgen/report.h"
#include "tfgen/bigmem.h"
#include "tfgen/status.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define TEXT_DIGITS 12
#define TEXT_WIDTH  19 /* "-1.23456789012e+300" */
#define MAX_NOTES   64
#define NOTE_LEN    400

struct tf_table {
    FILE *fp;
    tf_format fmt;
    const tf_column *cols;
    size_t ncol;
    size_t nrow;
    int header_done;
    char title[128];
    char notes[MAX_NOTES][NOTE_LEN];
    size_t nnote;
};

int tf_format_parse(const char *name, tf_format *fmt)
{
    static const char *names[] = {"text", "tsv", "csv", "json"};
    size_t i;

    for (i = 0; i < 4; i++)
        if (strcmp(name, names[i]) == 0) {
            *fmt = (tf_format)i;
            return TF_OK;
        }
    return TF_EINPUT;
}

/*
 * tf_report_num17 prints exactly what printf("%.17g") prints, several times
 * faster, because a 10^6-point sweep prints 7 10^6 numbers.  The 17 digits
 * are D = round(|v| 10^(16-X)) with X = floor(log10 |v|), rounded half to
 * even on the exact binary value (as glibc does), computed exactly in
 * 128-bit integers: with v = m 2^e (m < 2^53),
 *   X <= 16:  D = round(m 5^s 2^(e+s)), s = 16 - X <= 32, m 5^s < 2^128;
 *   X > 16:   D = round(m 2^(e-u) / 5^u), u = X - 16 <= 27, m 2^(e-u) < 2^127.
 * Outside that range (|v| below about 1e-16 or above about 1e40), and for
 * inf and nan, snprintf is called.  X comes from log10 and is corrected by
 * one when D falls outside [10^16, 10^17).
 */
#define NUM17_TEN16 10000000000000000ull
#define NUM17_TEN17 100000000000000000ull

/* 5^i for i = 0..27, the powers below 2^64. */
static const uint64_t pow5[28] = {1u,
                                  5u,
                                  25u,
                                  125u,
                                  625u,
                                  3125u,
                                  15625u,
                                  78125u,
                                  390625u,
                                  1953125u,
                                  9765625u,
                                  48828125u,
                                  244140625u,
                                  1220703125u,
                                  6103515625ull,
                                  30517578125ull,
                                  152587890625ull,
                                  762939453125ull,
                                  3814697265625ull,
                                  19073486328125ull,
                                  95367431640625ull,
                                  476837158203125ull,
                                  2384185791015625ull,
                                  11920928955078125ull,
                                  59604644775390625ull,
                                  298023223876953125ull,
                                  1490116119384765625ull,
                                  7450580596923828125ull};

/* 10^k for k = NUM17_P10_MIN..NUM17_P10_MIN+70 (nearest doubles), to
 * raise the exponent estimate where |v| reaches the next power of ten. */
#define NUM17_P10_MIN (-20)
static const double pow10_tab[71] = {
    1e-20, 1e-19, 1e-18, 1e-17, 1e-16, 1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9,
    1e-8,  1e-7,  1e-6,  1e-5,  1e-4,  1e-3,  1e-2,  1e-1,  1e0,   1e1,   1e2,   1e3,
    1e4,   1e5,   1e6,   1e7,   1e8,   1e9,   1e10,  1e11,  1e12,  1e13,  1e14,  1e15,
    1e16,  1e17,  1e18,  1e19,  1e20,  1e21,  1e22,  1e23,  1e24,  1e25,  1e26,  1e27,
    1e28,  1e29,  1e30,  1e31,  1e32,  1e33,  1e34,  1e35,  1e36,  1e37,  1e38,  1e39,
    1e40,  1e41,  1e42,  1e43,  1e44,  1e45,  1e46,  1e47,  1e48,  1e49,  1e50};

/* D for the decimal exponent x, into *d, and whether rounding went up
 * into *up; returns 0 when out of the exact range. */
static inline __attribute__((always_inline)) int num17_digits(uint64_t m, int e, int x, uint64_t *d,
                                                              int *up)
{
    unsigned __int128 big, q, r;
    int s = 16 - x;

    if (s >= 0) {
        int t;

        if (s > 32)
            return 0;
        big = (unsigned __int128)m * (s > 27 ? pow5[27] : pow5[s]);
        if (s > 27)
            big *= pow5[s - 27]; /* m 5^s < 2^53 5^32 < 2^128 */
        t = e + s;
        if (t >= 0) {
            if (t > 10)
                return 0; /* D would be far above 10^17: x is wrong */
            *d = (uint64_t)(big << t);
            *up = 0;
            return 1;
        }
        t = -t;
        if (t >= 127)
            return 0;
        {
            /* Half to even without a branch (which way it goes is data):
             * adding half - 1, plus 1 when the quotient is odd, carries
             * into the quotient exactly when it must round up.  The sum
             * stays below 2^128: big < 2^127.3 and half <= 2^125. */
            unsigned __int128 down = big >> t, half = ((unsigned __int128)1) << (t - 1);

            q = (big + (half - 1) + (down & 1u)) >> t;
            *up = q != down;
        }
    } else {
        uint64_t p5;
        int u = -s;

        if (u > 27 || e - u < 0 || e - u > 74)
            return 0;
        p5 = pow5[u];
        big = ((unsigned __int128)m) << (e - u);
        q = big / p5;
        r = big % p5;
        /* 5^u is odd, so 2r = 5^u (a tie) cannot happen. */
        *up = 2 * r > p5;
        q += (unsigned)*up;
    }
    if (q >> 64)
        return 0;
    *d = (uint64_t)q;
    return 1;
}

/* "00" to "99", for the exponent's digits. */
static const char digit_pairs[201] = "00010203040506070809101112131415161718192021222324"
                                     "25262728293031323334353637383940414243444546474849"
                                     "50515253545556575859606162636465666768697071727374"
                                     "75767778798081828384858687888990919293949596979899";

/*
 * The digits are made in registers and stored whole, never written a byte
 * at a time and read back: a wide load of bytes still in the store buffer
 * cannot be forwarded and stalls for a dozen cycles, several times a
 * number.  A string of up to 16 digits is an unsigned __int128 whose byte
 * i (from the low end) is character i, as little-endian memory holds it;
 * store8 puts 8 such bytes in memory order on any byte order.
 */
#define ASCII_ZEROS 0x3030303030303030ull

static void store8(char *p, uint64_t w)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    w = __builtin_bswap64(w);
#endif
    memcpy(p, &w, 8);
}

static void store16(char *p, unsigned __int128 s)
{
    store8(p, (uint64_t)s);
    store8(p + 8, (uint64_t)(s >> 64));
}

#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#define HAVE_SIXTEEN 1

/*
 * eight_digits of a and of b at once in the 16-bit lanes of SSE2
 * registers: a's characters in bytes 0-7, b's in bytes 8-15.  Each number
 * is split into two 4-digit halves v (dividing by 10^4 as a multiply by
 * 0xd1b71759 / 2^45, exact below 2^32); each half fills four lanes, which
 * give v / 1000, v / 100, v / 10 and v by two high-half multiplies (4v
 * times 8389, 5243, 6554, 32768 over 2^16, then a lane's own power of two:
 * floor(v c / 2^(14 + k)), exact for v < 10^4), and subtracting ten times
 * the lane below leaves one digit a lane.  Compared with eight_digits on
 * every a and b below 10^8 when it was written; eight_digits below is the
 * same without SSE2.
 */
static __m128i sixteen_digits(uint32_t a, uint32_t b)
{
    const __m128i x = _mm_set_epi64x((long long)b, (long long)a);
    const __m128i div = _mm_set_epi16(-32768, 6554, 5243, 8389, -32768, 6554, 5243, 8389);
    const __m128i shift = _mm_set_epi16(-32768, 16384, 2048, 128, -32768, 16384, 2048, 128);
    __m128i q = _mm_srli_epi64(_mm_mul_epu32(x, _mm_set1_epi32((int)0xd1b71759u)), 45);
    __m128i r = _mm_sub_epi32(x, _mm_mul_epu32(q, _mm_set1_epi32(10000)));
    /* halves as 16-bit lanes (below 10^4, so the signed pack keeps them),
     * times 4 */
    __m128i qr = _mm_or_si128(q, _mm_slli_epi64(r, 32));
    __m128i h = _mm_slli_epi16(_mm_packs_epi32(qr, qr), 2);
    __m128i va, vb;

    h = _mm_unpacklo_epi16(h, h);
    va = _mm_mulhi_epu16(_mm_mulhi_epu16(_mm_unpacklo_epi32(h, h), div), shift);
    vb = _mm_mulhi_epu16(_mm_mulhi_epu16(_mm_unpackhi_epi32(h, h), div), shift);
    va = _mm_sub_epi16(va, _mm_slli_epi64(_mm_mullo_epi16(va, _mm_set1_epi16(10)), 16));
    vb = _mm_sub_epi16(vb, _mm_slli_epi64(_mm_mullo_epi16(vb, _mm_set1_epi16(10)), 16));
    return _mm_add_epi8(_mm_packus_epi16(va, vb), _mm_set1_epi8('0'));
}
#else
#define HAVE_SIXTEEN 0

/* The 8 digits of n < 10^8 as characters, first digit in the low byte:
 * split into two 4-digit lanes, then 2-digit and 1-digit lanes, dividing
 * every lane at once by multiplying with a rounded-up reciprocal (5243 /
 * 2^19 is 1/100 exactly enough below 10^4, 103 / 2^10 is 1/10 below 100;
 * no lane's product reaches the next lane). */
static uint64_t eight_digits(uint32_t n)
{
    uint64_t y = (uint64_t)(n / 10000u) | ((uint64_t)(n % 10000u) << 32), hi;

    hi = ((y * 5243u) >> 19) & 0x000000ff000000ffull;
    y = hi | ((y - hi * 100u) << 16);
    hi = ((y * 103u) >> 10) & 0x000f000f000f000full;
    y = hi | ((y - hi * 10u) << 8);
    return y | ASCII_ZEROS;
}
#endif

/*
 * Writes D (10^16 <= D < 10^17) with decimal exponent x at p as printf's
 * %.17g lays it out (trailing zeros of the fraction dropped); returns the
 * end.  Each layout stores fixed-size runs and then sets the length; the
 * longest reach is 25 bytes past p, within the 32 bytes buf provides.
 */
static char *num17_layout(char *p, uint64_t d, int x)
{
    uint32_t hi8 = (uint32_t)(d / 100000000u), lo8 = (uint32_t)(d % 100000000u);
    char first = (char)('0' + hi8 / 100000000u);
#if HAVE_SIXTEEN
    __m128i v = sixteen_digits(hi8 % 100000000u, lo8);
    uint64_t w1 = (uint64_t)_mm_cvtsi128_si64(v),
             w2 = (uint64_t)_mm_cvtsi128_si64(_mm_unpackhi_epi64(v, v));
#else
    uint64_t w1 = eight_digits(hi8 % 100000000u), w2 = eight_digits(lo8);
#endif
    /* digits 1..16, and the index of the last nonzero digit (0 to 16):
     * trailing '0' characters are the high zero bytes of w ^ ASCII_ZEROS */
    unsigned __int128 rest = (unsigned __int128)w2 << 64 | w1;
    uint64_t z1 = w1 ^ ASCII_ZEROS, z2 = w2 ^ ASCII_ZEROS;
    int trailing = z2 ? __builtin_clzll(z2) / 8 : 8 + (z1 ? __builtin_clzll(z1) / 8 : 8);
    int last = 16 - trailing;

    if (x < -4 || x >= 17) {
        /* d.ddd...e+XX, at least two exponent digits */
        *p = first;
        p[1] = '.';
        store16(p + 2, rest);
        p += last > 0 ? 2 + last : 1;
        *p++ = 'e';
        *p++ = x < 0 ? '-' : '+';
        if (x < 0)
            x = -x;
        if (x >= 100)
            *p++ = (char)('0' + x / 100);
        memcpy(p, digit_pairs + 2 * (x % 100), 2);
        p += 2;
    } else if (x >= 0) {
        /* x + 1 integer digits; a fraction goes one place up, past the
         * point: digits x + 1 on are rest shifted down by x characters
         * (16 - x of them, so 8 bytes hold them when x >= 8) */
        *p = first;
        store16(p + 1, rest);
        if (last > x) {
            unsigned __int128 frac = rest >> (8 * x);

            p[x + 1] = '.';
            if (x >= 8)
                store8(p + x + 2, (uint64_t)frac);
            else
                store16(p + x + 2, frac);
            p += last + 2;
        } else {
            p += x + 1;
        }
    } else {
        /* 0.000ddd: -x - 1 zeros after the point */
        memcpy(p, "0.0000", 6);
        p += 1 - x;
        *p = first;
        store16(p + 1, rest);
        p += last + 1;
    }
    return p;
}

int tf_report_num17(char *buf, double v)
{
    char *p = buf;
    uint64_t bits, m, d = 0;
    int bexp, e, x, tries, up;

    memcpy(&bits, &v, sizeof bits);
    bexp = (int)((bits >> 52) & 0x7ff);
    m = bits & ((1ull << 52) - 1);
    if (bexp == 0x7ff)
        return snprintf(buf, 32, "%.17g", v);
    if (bits >> 63)
        *p++ = '-';
    if (bexp == 0 && m == 0) {
        *p++ = '0';
        *p = '\0';
        return (int)(p - buf);
    }
    if (bexp == 0) {
        e = -1074;
    } else {
        m |= 1ull << 52;
        e = bexp - 1075;
    }
    /* floor(log10 |v|): from the binary exponent (e2 log10(2), low by at
     * most one) and one comparison with the table; the loop below corrects
     * what rounding in the table may leave.  Subnormals use log10. */
    if (bexp == 0) {
        x = (int)floor(log10(fabs(v)));
    } else {
        /* floor(k log10 2) as floor(k 78913 / 2^18), exact for |k| <= 1650 */
        int k = bexp - 1023;

        x = k >= 0 ? (k * 78913) >> 18 : -((-k * 78913 + (1 << 18) - 1) >> 18);
    }
    if (bexp != 0 && x + 1 >= NUM17_P10_MIN && x + 1 < NUM17_P10_MIN + 71)
        x += fabs(v) >= pow10_tab[x + 1 - NUM17_P10_MIN]; /* no branch: it is data */
    for (tries = 0;; tries++) {
        if (tries == 4 || !num17_digits(m, e, x, &d, &up))
            return snprintf(buf, 32, "%.17g", v);
        if (d >= NUM17_TEN17) {
            x++;
        } else if (d < NUM17_TEN16) {
            x--;
        } else if (d == NUM17_TEN16 && up) {
            /* |v| just below 10^x, rounded up to it: the exponent is x - 1
             * unless 17 digits there round up to 10^17 as well, in which
             * case printf's rounded exponent is x after all. */
            uint64_t d1;
            int up1;

            if (!num17_digits(m, e, x - 1, &d1, &up1))
                return snprintf(buf, 32, "%.17g", v);
            if (d1 < NUM17_TEN17) {
                d = d1;
                x--;
            }
            break;
        } else {
            break;
        }
    }
    p = num17_layout(p, d, x);
    *p = '\0';
    return (int)(p - buf);
}

static void json_string(FILE *fp, const char *s)
{
    putc('"', fp);
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;

        if (ch == '"' || ch == '\\')
            fprintf(fp, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(fp, "\\u%04x", ch);
        else
            putc(ch, fp);
    }
    putc('"', fp);
}

static void csv_string(FILE *fp, const char *s)
{
    if (strpbrk(s, ",\"\n\r") == NULL) {
        fputs(s, fp);
        return;
    }
    putc('"', fp);
    for (; *s; s++) {
        if (*s == '"')
            putc('"', fp);
        putc(*s, fp);
    }
    putc('"', fp);
}

static size_t text_width(const tf_column *c)
{
    size_t w = strlen(c->name);

    return w > TEXT_WIDTH ? w : TEXT_WIDTH;
}

static void write_header(tf_table *t)
{
    size_t i;
    char sep = t->fmt == TF_FMT_CSV ? ',' : '\t';

    t->header_done = 1;
    switch (t->fmt) {
    case TF_FMT_TEXT:
        fprintf(t->fp, "# %s\n", t->title);
        for (i = 0; i < t->nnote; i++)
            fprintf(t->fp, "# %s\n", t->notes[i]);
        for (i = 0; i < t->ncol; i++)
            fprintf(t->fp, "%s%*s", i ? " " : "# ", (int)(text_width(&t->cols[i]) - (i ? 0 : 2)),
                    t->cols[i].name);
        putc('\n', t->fp);
        break;
    case TF_FMT_TSV:
    case TF_FMT_CSV:
        for (i = 0; i < t->ncol; i++) {
            if (i)
                putc(sep, t->fp);
            fputs(t->cols[i].name, t->fp);
        }
        putc('\n', t->fp);
        break;
    case TF_FMT_JSON:
        fputs("{\"report\": ", t->fp);
        json_string(t->fp, t->title);
        fputs(", \"columns\": [", t->fp);
        for (i = 0; i < t->ncol; i++) {
            if (i)
                fputs(", ", t->fp);
            json_string(t->fp, t->cols[i].name);
        }
        fputs("], \"rows\": [", t->fp);
        break;
    }
}

int tf_table_begin(FILE *fp, tf_format fmt, const char *title, const tf_column *cols, size_t ncol,
                   tf_table **out, char *err)
{
    tf_table *t = calloc(1, sizeof *t);

    *out = NULL;
    if (t == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    t->fp = fp;
    t->fmt = fmt;
    t->cols = cols;
    t->ncol = ncol;
    snprintf(t->title, sizeof t->title, "%s", title);
    *out = t;
    return TF_OK;
}

int tf_table_note(tf_table *t, const char *fmt, ...)
{
    va_list ap;

    if (t->nnote == MAX_NOTES)
        return TF_EINPUT;
    va_start(ap, fmt);
    vsnprintf(t->notes[t->nnote], NOTE_LEN, fmt, ap);
    va_end(ap);
    /* A note written after the text header has gone out is a trailing comment. */
    if (t->header_done && t->fmt == TF_FMT_TEXT)
        fprintf(t->fp, "# %s\n", t->notes[t->nnote]);
    else
        t->nnote++;
    return TF_OK;
}

static int missing(const tf_cell *c)
{
    return c->null || isnan(c->num);
}

/* Bytes of a tsv or csv row gathered before one fwrite: a sweep's rows are
 * numbers only, and one write per row instead of one per character is
 * most of the speed of a 10^6-row table. */
#define ROWBUF 2048

/* A tsv or csv row: numbers (17 digits) and integers go through a row
 * buffer; a string cell flushes it and is written directly. */
static void delimited_row(tf_table *t, const tf_cell *cells)
{
    char row[ROWBUF];
    size_t i, len = 0;
    char sep = t->fmt == TF_FMT_CSV ? ',' : '\t';

    for (i = 0; i < t->ncol; i++) {
        const tf_cell *c = &cells[i];
        tf_coltype type = t->cols[i].type;

        if (len + 64 > ROWBUF) {
            fwrite(row, 1, len, t->fp);
            len = 0;
        }
        if (i)
            row[len++] = sep;
        if (type == TF_COL_STR) {
            fwrite(row, 1, len, t->fp);
            len = 0;
            if (t->fmt == TF_FMT_CSV)
                csv_string(t->fp, c->str);
            else
                fputs(c->str, t->fp);
        } else if (type == TF_COL_INT) {
            len += (size_t)snprintf(row + len, 32, "%ld", c->i);
        } else if (!missing(c)) {
            len += (size_t)tf_report_num17(row + len, c->num);
        }
    }
    row[len++] = '\n';
    fwrite(row, 1, len, t->fp);
}

int tf_table_row(tf_table *t, const tf_cell *cells)
{
    char buf[64];
    size_t i;

    if (!t->header_done)
        write_header(t);
    if (t->fmt == TF_FMT_TSV || t->fmt == TF_FMT_CSV) {
        delimited_row(t, cells);
        t->nrow++;
        return ferror(t->fp) ? TF_EIO : TF_OK;
    }
    if (t->fmt == TF_FMT_JSON)
        fputs(t->nrow ? ",\n  [" : "\n  [", t->fp);
    for (i = 0; i < t->ncol; i++) {
        const tf_cell *c = &cells[i];
        tf_coltype type = t->cols[i].type;

        switch (t->fmt) {
        case TF_FMT_TEXT:
            if (type == TF_COL_STR)
                snprintf(buf, sizeof buf, "%s", c->str);
            else if (type == TF_COL_INT)
                snprintf(buf, sizeof buf, "%ld", c->i);
            else if (missing(c))
                snprintf(buf, sizeof buf, "-");
            else
                snprintf(buf, sizeof buf, "%.*g", TEXT_DIGITS, c->num);
            fprintf(t->fp, "%s%*s", i ? " " : "", (int)text_width(&t->cols[i]), buf);
            break;
        case TF_FMT_TSV:
        case TF_FMT_CSV:
            break; /* delimited_row */
        case TF_FMT_JSON:
            if (i)
                fputs(", ", t->fp);
            if (type == TF_COL_STR) {
                json_string(t->fp, c->str);
            } else if (type == TF_COL_INT) {
                fprintf(t->fp, "%ld", c->i);
            } else if (missing(c) || isinf(c->num)) {
                fputs("null", t->fp);
            } else {
                tf_report_num17(buf, c->num);
                fputs(buf, t->fp);
            }
            break;
        }
    }
    fputs(t->fmt == TF_FMT_JSON ? "]" : "\n", t->fp);
    t->nrow++;
    return ferror(t->fp) ? TF_EIO : TF_OK;
}

int tf_table_end(tf_table *t, char *err)
{
    size_t i;
    int bad;

    if (t == NULL)
        return TF_OK;
    if (!t->header_done)
        write_header(t);
    if (t->fmt == TF_FMT_JSON) {
        fputs(t->nrow ? "\n], \"notes\": [" : "], \"notes\": [", t->fp);
        for (i = 0; i < t->nnote; i++) {
            if (i)
                fputs(", ", t->fp);
            json_string(t->fp, t->notes[i]);
        }
        fputs("]}\n", t->fp);
    }
    bad = ferror(t->fp);
    free(t);
    if (bad)
        return tf_status_set(err, TF_EIO, "write error");
    return TF_OK;
}

int tf_table_close(tf_table *t, int rc, char *err)
{
    if (rc == TF_OK)
        return tf_table_end(t, err);
    if (t != NULL && !t->header_done)
        free(t); /* failed before its first row: the table writes nothing */
    else
        tf_table_end(t, NULL);
    if (rc == TF_EIO)
        return tf_status_set(err, TF_EIO, "write error");
    return rc;
}

/*
 * Long tsv and csv tables go through a pipeline.  Two threads format
 * blocks of BLOCK_ROWS rows into SLOTS buffers, taking block numbers in
 * order, while the calling thread writes the finished blocks in order, so
 * that the kernel's copy of one block overlaps the formatting of the next.
 * Block b goes to slot b % SLOTS, which is free once block b - SLOTS has
 * been written.  One mutex and one condition variable guard the counters;
 * a failed write or fill sets stop, and the formatters quit at their next
 * block.  The rows come from a table in memory or, streamed, from a fill
 * function each formatter calls for its block into a buffer of its own:
 * then no table of the whole grid is ever touched, which on a virtual
 * machine, where each fresh megabyte costs milliseconds of page faults, is
 * much of the time of a long table.  Small blocks keep the slots small,
 * and the slots and the formatters' row buffers share one buffer from
 * tf_bigmem_alloc, at least TF_BIGMEM_MIN long so that it is advised onto
 * a huge page: the 0.7 MB a 3-output Bode touches there took about 170
 * page faults of 20-30 us each on the machine of doc/performance.md, now
 * one.  (Smaller blocks touch fewer pages but write less at a time, and
 * 256-row blocks made the 10^5-point table slower as a whole.)
 */
#define BLOCK_ROWS     TF_TABLE_FILL_ROWS
#define SLOTS          4
#define FORMAT_THREADS 2
/* The longest formatted number ("-2.2250738585072014e-308", 24 bytes) with
 * its separator, and the 32 bytes tf_report_num17 may write. */
#define CELL_MAX  25
#define NUM17_BUF 32

typedef struct {
    const tf_table *t;
    const double *v; /* the table, or NULL when fill supplies the rows */
    tf_table_fill_fn fill;
    void *ctx;
    size_t nrow, nblock;
    pthread_mutex_t lock;
    pthread_cond_t changed;
    size_t next;    /* the next block to format */
    size_t written; /* blocks written so far */
    int stop;
    int fill_rc;       /* the first failed block's status (lowest block) */
    size_t fill_block; /* and its number */
    char fill_err[TF_ERRLEN];
    char *buf[SLOTS];
    double *rows[FORMAT_THREADS + 1]; /* each formatter's fill buffer (NULL with v) */
    size_t started;                   /* formatters started, each taking rows[started] */
    size_t len[SLOTS];
    int ready[SLOTS]; /* the slot holds a formatted block not yet written */
} pipeline;

/* Formats n rows of ncol numbers from v into out; returns the length. */
static size_t format_rows(const pipeline *pl, const double *v, size_t n, char *out)
{
    const size_t ncol = pl->t->ncol;
    char sep = pl->t->fmt == TF_FMT_CSV ? ',' : '\t', *q = out;
    size_t i, k;

    for (i = 0; i < n; i++) {
        const double *row = v + i * ncol;

        for (k = 0; k < ncol; k++) {
            if (k)
                *q++ = sep;
            if (!isnan(row[k]))
                q += tf_report_num17(q, row[k]);
        }
        *q++ = '\n';
    }
    return (size_t)(q - out);
}

static size_t block_rows(const pipeline *pl, size_t b)
{
    size_t from = b * BLOCK_ROWS;

    return pl->nrow - from < BLOCK_ROWS ? pl->nrow - from : BLOCK_ROWS;
}

/* Block b's rows: in the table, or filled into rows (BLOCK_ROWS x ncol).
 * A failed fill is recorded (the lowest block's) and stops the pipeline;
 * returns NULL then. */
static const double *block_source(pipeline *pl, size_t b, double *rows)
{
    char err[TF_ERRLEN];
    int rc;

    if (pl->v != NULL)
        return pl->v + b * BLOCK_ROWS * pl->t->ncol;
    rc = pl->fill(pl->ctx, b * BLOCK_ROWS, block_rows(pl, b), rows, err);
    if (rc == TF_OK)
        return rows;
    pthread_mutex_lock(&pl->lock);
    if (pl->fill_rc == TF_OK || b < pl->fill_block) {
        pl->fill_rc = rc;
        pl->fill_block = b;
        memcpy(pl->fill_err, err, sizeof err);
    }
    pl->stop = 1;
    pthread_cond_broadcast(&pl->changed);
    pthread_mutex_unlock(&pl->lock);
    return NULL;
}

/* A formatting thread's body. */
static void *format_blocks(void *arg)
{
    pipeline *pl = arg;
    double *rows;

    pthread_mutex_lock(&pl->lock);
    rows = pl->rows[pl->started++];
    for (;;) {
        const double *v;
        size_t b, len;

        while (!pl->stop && pl->next < pl->nblock && pl->next >= pl->written + SLOTS)
            pthread_cond_wait(&pl->changed, &pl->lock);
        if (pl->stop || pl->next >= pl->nblock)
            break;
        b = pl->next++;
        pthread_mutex_unlock(&pl->lock);
        if ((v = block_source(pl, b, rows)) == NULL) {
            pthread_mutex_lock(&pl->lock);
            break;
        }
        len = format_rows(pl, v, block_rows(pl, b), pl->buf[b % SLOTS]);
        pthread_mutex_lock(&pl->lock);
        pl->len[b % SLOTS] = len;
        pl->ready[b % SLOTS] = 1;
        pthread_cond_broadcast(&pl->changed);
    }
    pthread_mutex_unlock(&pl->lock);
    return NULL;
}

/* Writes a block: straight to the descriptor fd when there is one (fp's
 * buffer emptied before the first block), so that a long table is not
 * copied once more through stdio's buffer.  What a failed write leaves is
 * written through fp, which then fails as the descriptor did and keeps
 * the error and errno as any stdio write would. */
static int put_block(FILE *fp, int fd, const char *p, size_t len)
{
    while (fd >= 0 && len > 0) {
        ssize_t n = write(fd, p, len);

        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        p += n;
        len -= (size_t)n;
    }
    return len == 0 || fwrite(p, 1, len, fp) == len;
}

/* Writes every block in order, formatting on the calling thread what no
 * formatter took (all of it when no thread could be started).  Returns
 * TF_EIO on a failed write, -1 when a fill failed (pl->fill_rc says why). */
static int write_blocks(pipeline *pl, int nthread, double *rows)
{
    /* a stream without a descriptor (a string in memory) is written as such */
    int fd = fflush(pl->t->fp) == 0 ? fileno(pl->t->fp) : -1;
    size_t b;

    for (b = 0; b < pl->nblock; b++) {
        size_t s = b % SLOTS;
        int ok;

        if (nthread == 0) {
            const double *v = block_source(pl, b, rows);

            if (v == NULL)
                return -1;
            pl->len[s] = format_rows(pl, v, block_rows(pl, b), pl->buf[s]);
        } else {
            pthread_mutex_lock(&pl->lock);
            while (!pl->ready[s] && pl->fill_rc == TF_OK)
                pthread_cond_wait(&pl->changed, &pl->lock);
            ok = pl->ready[s];
            pthread_mutex_unlock(&pl->lock);
            if (!ok)
                return -1;
        }
        ok = put_block(pl->t->fp, fd, pl->buf[s], pl->len[s]);
        pthread_mutex_lock(&pl->lock);
        pl->ready[s] = 0;
        pl->written++;
        pl->stop |= !ok;
        pthread_cond_broadcast(&pl->changed);
        pthread_mutex_unlock(&pl->lock);
        if (!ok)
            return TF_EIO;
    }
    return TF_OK;
}

/* Runs the pipeline over pl's rows (v or fill already set). */
static int run_pipeline(tf_table *t, pipeline *pl, char *err)
{
    pthread_t th[FORMAT_THREADS];
    /* the row buffers first (doubles), then the slots */
    size_t slot_bytes, rows_bytes, total, i;
    char *mem;
    int nthread = 0, rc;

    pl->t = t;
    pl->nblock = (pl->nrow + BLOCK_ROWS - 1) / BLOCK_ROWS;
    slot_bytes = BLOCK_ROWS * t->ncol * CELL_MAX + NUM17_BUF;
    rows_bytes = pl->v ? 0 : BLOCK_ROWS * t->ncol * sizeof(double);
    total = (FORMAT_THREADS + 1) * rows_bytes + SLOTS * slot_bytes;
    mem = tf_bigmem_alloc(total < TF_BIGMEM_MIN ? TF_BIGMEM_MIN : total);
    if (mem == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i <= FORMAT_THREADS; i++)
        pl->rows[i] = pl->v ? NULL : (double *)(void *)(mem + i * rows_bytes);
    for (i = 0; i < SLOTS; i++)
        pl->buf[i] = mem + (FORMAT_THREADS + 1) * rows_bytes + i * slot_bytes;
    pthread_mutex_init(&pl->lock, NULL);
    pthread_cond_init(&pl->changed, NULL);
    while (nthread < FORMAT_THREADS && pthread_create(&th[nthread], NULL, format_blocks, pl) == 0)
        nthread++;
    /* without a formatter, the calling thread fills into the last buffer */
    rc = write_blocks(pl, nthread, pl->rows[FORMAT_THREADS]);
    if (rc != TF_OK) { /* let the formatters see it and quit */
        pthread_mutex_lock(&pl->lock);
        pl->stop = 1;
        pthread_cond_broadcast(&pl->changed);
        pthread_mutex_unlock(&pl->lock);
    }
    for (i = 0; i < (size_t)nthread; i++)
        pthread_join(th[i], NULL);
    pthread_cond_destroy(&pl->changed);
    pthread_mutex_destroy(&pl->lock);
    tf_bigmem_free(mem);
    if (pl->fill_rc != TF_OK)
        return tf_status_set(err, pl->fill_rc, "%s", pl->fill_err);
    t->nrow += pl->nrow;
    if (rc != TF_OK || ferror(t->fp))
        return tf_status_set(err, TF_EIO, "write error");
    return TF_OK;
}

/* 1 when nrow rows of t go through the pipeline. */
static int pipelined(const tf_table *t, size_t nrow)
{
    return (t->fmt == TF_FMT_TSV || t->fmt == TF_FMT_CSV) && nrow >= TF_TABLE_PARALLEL_ROWS;
}

/* Writes rows one at a time (every format). */
static int serial_rows(tf_table *t, const double *v, size_t nrow)
{
    tf_cell *cells = calloc(t->ncol ? t->ncol : 1, sizeof *cells);
    size_t i, k;
    int rc = TF_OK;

    if (cells == NULL)
        return TF_ENOMEM;
    for (i = 0; i < nrow && rc == TF_OK; i++) {
        for (k = 0; k < t->ncol; k++)
            cells[k].num = v[i * t->ncol + k];
        rc = tf_table_row(t, cells);
    }
    free(cells);
    return rc;
}

int tf_table_numeric_rows(tf_table *t, const double *v, size_t nrow, char *err)
{
    pipeline pl;
    int rc;

    if (!t->header_done)
        write_header(t);
    if (!pipelined(t, nrow)) {
        rc = serial_rows(t, v, nrow);
        if (rc == TF_ENOMEM)
            return tf_status_set(err, TF_ENOMEM, "out of memory");
        return rc == TF_OK ? TF_OK : tf_status_set(err, rc, "write error");
    }
    memset(&pl, 0, sizeof pl);
    pl.v = v;
    pl.nrow = nrow;
    return run_pipeline(t, &pl, err);
}

/* One thread's share of fill_table: blocks taken in order from a counter. */
typedef struct {
    pipeline *pl;
    double *table;
} filler;

static void *fill_share(void *arg)
{
    filler *f = arg;
    pipeline *pl = f->pl;
    const size_t ncol = pl->t->ncol;

    for (;;) {
        size_t b;
        int stop;

        pthread_mutex_lock(&pl->lock);
        b = pl->next++;
        stop = pl->stop || b >= pl->nblock;
        pthread_mutex_unlock(&pl->lock);
        if (stop || block_source(pl, b, f->table + b * BLOCK_ROWS * ncol) == NULL)
            break;
    }
    return NULL;
}

/* Fills every row of pl into table (nrow x ncol) on two threads; the
 * status of the lowest failed block. */
static int fill_table(pipeline *pl, double *table, char *err)
{
    filler f = {pl, table};
    pthread_t tid;
    int threaded;

    pl->nblock = (pl->nrow + BLOCK_ROWS - 1) / BLOCK_ROWS;
    pthread_mutex_init(&pl->lock, NULL);
    pthread_cond_init(&pl->changed, NULL);
    threaded = pl->nblock > 1 && pthread_create(&tid, NULL, fill_share, &f) == 0;
    fill_share(&f);
    if (threaded)
        pthread_join(tid, NULL);
    pthread_cond_destroy(&pl->changed);
    pthread_mutex_destroy(&pl->lock);
    if (pl->fill_rc != TF_OK)
        return tf_status_set(err, pl->fill_rc, "%s", pl->fill_err);
    return TF_OK;
}

int tf_table_numeric_fill(tf_table *t, size_t nrow, tf_table_fill_fn fill, void *ctx, int stream,
                          char *err)
{
    pipeline pl;
    double *table;
    int rc;

    memset(&pl, 0, sizeof pl);
    pl.t = t;
    pl.fill = fill;
    pl.ctx = ctx;
    pl.nrow = nrow;
    if (stream && pipelined(t, nrow)) {
        if (!t->header_done)
            write_header(t);
        return run_pipeline(t, &pl, err);
    }
    table = tf_bigmem_alloc((nrow ? nrow : 1) * t->ncol * sizeof *table);
    if (table == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu rows", nrow);
    rc = fill_table(&pl, table, err);
    if (rc == TF_OK)
        rc = tf_table_numeric_rows(t, table, nrow, err);
    tf_bigmem_free(table);
    return rc;
}

int tf_report_shortest(char *buf, size_t len, double v)
{
    int prec, n = 0, x;
    char *e;

    for (prec = 1; prec <= 17; prec++) {
        n = snprintf(buf, len, "%.*g", prec, v);
        if (!isfinite(v) || strtod(buf, NULL) == v)
            break;
    }
    /* %g writes 100 at one digit as 1e+02: plain decimals from 1e-4 up to
     * 1e16, where a double's integers are still written exactly. */
    if (prec <= 17 && (e = strchr(buf, 'e')) != NULL && (x = atoi(e + 1)) >= -4 && x < 16)
        n = snprintf(buf, len, "%.*f", prec - 1 - x > 0 ? prec - 1 - x : 0, v);
    return n;
}
