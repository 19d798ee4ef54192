/* options.c: the command line's options, one table row each, and the parser that reads them. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "tfgen/quantity.h"
#include "tfgen/iso2631.h"
#include "tfgen/status.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef TFGEN_VERSION
#define TFGEN_VERSION "0.1.0"
#endif

/* The help text: every option, in synopsis form (--help). */
static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: tfgen [--model FILE] [--set NAME=VALUE ...] [--output LIST]\n"
            "             [--quantity disp|vel|acc] [--fmin HZ] [--fmax HZ] [--points N] [--rad]\n"
            "             [--format text|tsv|csv|json] [-o FILE] [REPORT]\n"
            "\n"
            "Frequency-domain analysis of lumped mass-spring-damper models; without\n"
            "--model, the seated human body of the paper (data/seated12.model).\n"
            "\n"
            "Reports (one at a time; --bode when none is given):\n"
            "  --bode                 gain (dB) and phase (degrees) on the frequency grid\n"
            "  --poles                poles with wn, f, zeta, tau, like MATLAB's damp\n"
            "  --zeros                transmission zeros of each output\n"
            "  --zpk                  gain, zeros and poles of each output\n"
            "  --tf                   numerator and denominator coefficients (Figures 21-23),\n"
            "                         with a self-check against the state-space response\n"
            "  --check-paper          every coefficient printed in Figures 21-23 against the\n"
            "                         model's (exit status 1 when one differs)\n"
            "  --peaks                resonance peaks of each output's gain, refined between\n"
            "                         grid points, with the nearest pole (range: --fmin/--fmax,\n"
            "                         else a decade beyond the poles and zeros)\n"
            "  --paper-peaks          peaks of the model beside those of the coefficients the\n"
            "                         paper prints, the largest gain deviation, and whether\n"
            "                         the printed denominator is stable\n"
            "  --figures[=DIR]        gnuplot scripts and data of Figures 20-23, 32-43 and\n"
            "                         the mode shapes into DIR (default plots; also\n"
            "                         --figures DIR)\n"
            "  --response LIST        biodynamic response functions on the frequency grid:\n"
            "                         apparent-mass, body-apparent-mass, impedance,\n"
            "                         transmissibility (to each --output mass), comma-separated\n"
            "  --response-peaks LIST  the peaks of those functions\n"
            "  --equations[=STYLE]    the equations of motion and M, B, K from the model, as\n"
            "                         text (default) or latex (a LaTeX document; also\n"
            "                         --equations STYLE)\n"
            "  --sweep NAME=FROM:TO:N[:log]\n"
            "                         each output's resonance peaks at N values of a parameter\n"
            "                         (NAME as for --set), linear or log spacing\n"
            "  --plot DIR             with --response or --sweep: also write gnuplot scripts\n"
            "                         and data of the report into DIR\n"
            "\n"
            "  --modes                undamped natural frequencies (Hz, rad/s) and mode shapes\n"
            "                         (max |component| = 1); with --damped, the damped modes\n"
            "                         (natural frequency, damping ratio) from the poles\n"
            "  --impulse              time response to a unit impulse of the input (1 N s;\n"
            "                         a motion: a step of 1 m/s in its velocity)\n"
            "  --step                 time response to a unit step of the input (1 N, 1 m/s^2)\n"
            "  --sine AMP[,HZ]        time response from rest to AMP sin(2 pi HZ t) of the\n"
            "                         input, N or m/s^2 (HZ default 5)\n"
            "\n"
            "Signals, random vibration and ISO 2631-1 (the outputs' accelerations):\n"
            "  --signal FILE          response to a measured input history: two columns, time\n"
            "                         (s, increasing) and value (N, or m/s^2 for a motion),\n"
            "                         linear between samples,\n"
            "                         exact at the samples (first-order hold)\n"
            "  --psd FILE             response PSDs to a stationary random input: two columns,\n"
            "                         frequency (Hz) and PSD (N^2/Hz, (m/s^2)^2/Hz), log-log\n"
            "                         lines between\n"
            "                         points, zero outside; r.m.s. values in the notes\n"
            "  --weighting W          ISO 2631-1 weighting Wb, Wc, Wd, We, Wf, Wj, Wk or none,\n"
            "                         in series with the accelerations (--signal, --step,\n"
            "                         --impulse, --sine, --psd, --bode; implies --quantity acc)\n"
            "  --weighting-curve W    the weighting filter alone on the frequency grid\n"
            "  --evaluate             with --signal or --psd: r.m.s., a_w, peak, crest,\n"
            "                         MTVV, VDV, A(8) and the EU 2002/44/EC ratios (weighting\n"
            "                         Wk unless --weighting)\n"
            "  --exposure HOURS       daily exposure for A(8) and VDV (default 8)\n"
            "  --axis-factor K        axis multiplying factor k (default 1.0)\n"
            "  --plot DIR             with --signal, --psd or --step: also gnuplot figures\n"
            "\n"
            "Time responses (samples t = 0, dt, ..., tmax, exact by the matrix exponential):\n"
            "  --tmax S               last sample, a multiple of --dt (default 2)\n"
            "  --dt S                 time step (default 0.001)\n"
            "\n"
            "Model and outputs:\n"
            "  --model FILE           read the model netlist from FILE\n"
            "  --set NAME=VALUE       override a parameter: mass.NAME=KG, link.NAME.k=K,\n"
            "                         link.NAME.c=C (k, c in the model's units); repeatable\n"
            "  --input IN             force:MASS, motion:MASS (a prescribed motion) or\n"
            "                         motion:ground (a moving frame); default: the model's\n"
            "  --output LIST          comma-separated outputs: MASS, rel:A:B (z_A - z_B; B may\n"
            "                         be ground), link:NAME (its force), reaction (the force\n"
            "                         the input passes in); default: the model's output line\n"
            "  --quantity Q           disp (default), vel or acc of the outputs; all (the three)\n"
            "                         for --impulse, --step and --sine\n"
            "\n"
            "Frequency grid (log-spaced, both ends included):\n"
            "  --fmin HZ              lowest frequency, > 0 (default 0.1)\n"
            "  --fmax HZ              highest frequency (default 100)\n"
            "  --points N             number of frequencies (default 500)\n"
            "  --rad                  print frequencies in rad/s instead of Hz\n"
            "\n"
            "Transfer-function forms (--tf):\n"
            "  --tf-style S           paper (default: 0.06667 s^22 + 1148 s^21 + ...),\n"
            "                         matlab (num = [...]; den = [...];) or latex, in --format\n"
            "                         text\n"
            "  --digits N             significant digits, 1-17 (default 4; matlab 17)\n"
            "\n"
            "Output:\n"
            "  --format F             text (default, gnuplot-ready), tsv, csv or json\n"
            "  -o, --out FILE         write to FILE (atomically) instead of standard output\n"
            "                         (- is standard output)\n"
            "  -h, --help             print this help and exit\n"
            "  -V, --version          print the version and exit\n"
            "\n"
            "Exit status: 0 success, 1 a check found a difference, 2 usage, input or\n"
            "numerical error.\n");
}

/* The characters of a decimal number. */
#define DECIMAL "0123456789+-.eE"

/* Parses a number option with an end-pointer check that quotes the bad text. */
static int parse_double(const char *opt, const char *text, double *v, char *err)
{
    char *end;

    /* Decimal only, as in a model file: strtod alone would take a leading
     * blank, hexadecimal (0x1p3) and "infinity". */
    if (strspn(text, DECIMAL) != strlen(text))
        return tf_status_set(err, TF_EINPUT, "%s: expected a finite number, got '%s'", opt, text);
    errno = 0;
    *v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(*v))
        return tf_status_set(err, TF_EINPUT, "%s: expected a finite number, got '%s'", opt, text);
    return TF_OK;
}

static int parse_size(const char *opt, const char *text, size_t *v, char *err)
{
    char *end;
    unsigned long long u;

    errno = 0;
    /* Digits only: strtoull would take a leading blank, and negate " -5". */
    if (text[0] == '\0' || strspn(text, "0123456789") != strlen(text))
        return tf_status_set(err, TF_EINPUT, "%s: expected a positive integer, got '%s'", opt,
                             text);
    u = strtoull(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE)
        return tf_status_set(err, TF_EINPUT, "%s: expected a positive integer, got '%s'", opt,
                             text);
    *v = (size_t)u;
    return TF_OK;
}

/* The setters: one per option that takes a value, each given the option's
 * spelling for its messages. */

static int set_model(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->model_path = v;
    return TF_OK;
}

static int set_set(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->sets[o->n_sets++] = v;
    return TF_OK;
}

static int set_output(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->outputs = v;
    return TF_OK;
}

static int set_quantity(struct opts *o, const char *opt, const char *v, char *err)
{
    if (strcmp(v, "all") == 0) {
        o->quantity_all = 1;
        return TF_OK;
    }
    o->quantity_set = 1;
    if (tf_quantity_parse(v, &o->quantity) != TF_OK)
        return tf_status_set(err, TF_EINPUT, "%s: expected disp, vel or acc, got '%s'", opt, v);
    return TF_OK;
}

static int set_fmin(struct opts *o, const char *opt, const char *v, char *err)
{
    o->fmin_set = 1;
    return parse_double(opt, v, &o->grid.fmin_hz, err);
}

static int set_fmax(struct opts *o, const char *opt, const char *v, char *err)
{
    o->fmax_set = 1;
    return parse_double(opt, v, &o->grid.fmax_hz, err);
}

static int set_points(struct opts *o, const char *opt, const char *v, char *err)
{
    return parse_size(opt, v, &o->grid.points, err);
}

static int set_format(struct opts *o, const char *opt, const char *v, char *err)
{
    if (tf_format_parse(v, &o->format) != TF_OK)
        return tf_status_set(err, TF_EINPUT, "%s: expected text, tsv, csv or json, got '%s'", opt,
                             v);
    return TF_OK;
}

/* -o - is standard output, as a model "-" is standard input. */
static int set_out(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->out_path = strcmp(v, "-") == 0 ? NULL : v;
    return TF_OK;
}

static int set_tf_style(struct opts *o, const char *opt, const char *v, char *err)
{
    if (tf_tfreport_style_parse(v, &o->tf_style) != TF_OK)
        return tf_status_set(err, TF_EINPUT, "%s: expected paper, matlab or latex, got '%s'", opt,
                             v);
    return TF_OK;
}

static int set_digits(struct opts *o, const char *opt, const char *v, char *err)
{
    size_t d = 0;
    int rc = parse_size(opt, v, &d, err);

    if (rc == TF_OK && (d < 1 || d > 17))
        rc = tf_status_set(err, TF_EINPUT, "%s: expected 1 to 17, got '%s'", opt, v);
    o->digits = (int)d;
    return rc;
}

/* --sine AMP[,HZ]; HZ defaults to TF_SINE_FREQ_DEFAULT. */
static int set_sine(struct opts *o, const char *opt, const char *v, char *err)
{
    tf_input *in = &o->sine;
    char *end;

    /* Decimal only, as parse_double: no blank, no hexadecimal. */
    if (strspn(v, DECIMAL) < strcspn(v, ","))
        return tf_status_set(err, TF_EINPUT, "%s: expected AMP[,HZ], got '%s'", opt, v);
    errno = 0;
    in->kind = TF_INPUT_SINE;
    in->amp = strtod(v, &end);
    in->freq_hz = TF_SINE_FREQ_DEFAULT;
    if (end == v || errno == ERANGE || !isfinite(in->amp) || (*end != '\0' && *end != ','))
        return tf_status_set(err, TF_EINPUT, "%s: expected AMP[,HZ], got '%s'", opt, v);
    if (*end == ',') {
        const char *f = end + 1;

        in->freq_hz = strtod(f, &end);
        if (end == f || *end != '\0' || errno == ERANGE || strspn(f, DECIMAL) != strlen(f) ||
            !(isfinite(in->freq_hz) && in->freq_hz > 0.0))
            return tf_status_set(err, TF_EINPUT, "%s: expected AMP,HZ with HZ > 0, got '%s'", opt,
                                 v);
    }
    return TF_OK;
}

static int set_tmax(struct opts *o, const char *opt, const char *v, char *err)
{
    return parse_double(opt, v, &o->tmax, err);
}

static int set_dt(struct opts *o, const char *opt, const char *v, char *err)
{
    return parse_double(opt, v, &o->dt, err);
}

static int set_figures(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->figures_dir = v;
    return TF_OK;
}

static int set_functions(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->response = v;
    return TF_OK;
}

static int set_equations(struct opts *o, const char *opt, const char *v, char *err)
{
    if (v != NULL && tf_equations_style_parse(v, &o->eq_style) != TF_OK)
        return tf_status_set(err, TF_EINPUT, "%s: expected text or latex, got '%s'", opt, v);
    return TF_OK;
}

static int set_sweep(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->sweep = v;
    return TF_OK;
}

static int set_plot(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->plot_dir = v;
    return TF_OK;
}

static int set_rad(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)v;
    (void)err;
    o->grid.rad = 1;
    return TF_OK;
}

static int set_input(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->input = v;
    return TF_OK;
}

static int set_damped(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)v;
    (void)err;
    o->damped = 1;
    return TF_OK;
}

static int set_signal(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->signal_path = v;
    return TF_OK;
}

static int set_psd(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)err;
    o->psd_path = v;
    return TF_OK;
}

/* --weighting W and --weighting-curve W: the library's message names the
 * accepted values. */
static int set_weighting(struct opts *o, const char *opt, const char *v, char *err)
{
    char inner[TF_ERRLEN];
    int curve = strcmp(opt, "--weighting-curve") == 0;
    int rc = tf_weighting_parse(v, curve ? &o->curve : &o->weighting, inner);

    if (rc != TF_OK)
        return tf_status_set(err, rc, "%s: %s", opt, inner);
    if (!curve)
        o->weighting_set = 1;
    return TF_OK;
}

static int set_evaluate(struct opts *o, const char *opt, const char *v, char *err)
{
    (void)opt;
    (void)v;
    (void)err;
    o->evaluate = 1;
    return TF_OK;
}

/* --exposure HOURS and --axis-factor K: finite and > 0. */
static int set_positive(struct opts *o, const char *opt, const char *v, char *err)
{
    int exposure = strcmp(opt, "--exposure") == 0;
    double *dst = exposure ? &o->exposure_h : &o->axis_k;
    int rc = parse_double(opt, v, dst, err);

    if (rc == TF_OK && !(*dst > 0.0))
        rc = tf_status_set(err, TF_EINPUT, "%s: expected a value > 0, got '%s'", opt, v);
    if (exposure)
        o->exposure_set = 1;
    else
        o->axis_set = 1;
    return rc;
}

/* Report bits for the applies column. */
#define B(r) (1u << (r))
#define ALL  ((1u << R_COUNT) - 1u)
/* The reports that work on a frequency grid or range. */
#define GRID                                                                                       \
    (B(R_BODE) | B(R_TF) | B(R_PEAKS) | B(R_PAPER_PEAKS) | B(R_FIGURES) | B(R_RESPONSE) |          \
     B(R_RESPONSE_PEAKS) | B(R_SWEEP) | B(R_PSD) | B(R_WEIGHTING_CURVE))
#define TIME (B(R_IMPULSE) | B(R_SINE) | B(R_FIGURES) | B(R_STEP))
/* The reports of an input signal or spectrum (signal.c). */
#define SIGNAL (B(R_SIGNAL) | B(R_PSD))
/* The reports of a measured quantity (--check-paper refuses all but disp). */
#define QUANTITY                                                                                   \
    (ALL &                                                                                         \
     ~(B(R_MODES) | B(R_RESPONSE) | B(R_RESPONSE_PEAKS) | B(R_EQUATIONS) | B(R_WEIGHTING_CURVE)))

/*
 * One row per option: its long name (getopt_long), short letter (or 0),
 * argument kind, the report it chooses (or -1 for a setting), the reports
 * a setting applies to (an error names both otherwise), whether it may be
 * given more than once (a repeated option with a value is an error, so
 * that a later value never silently wins), and its setter.  --help and
 * --version are answered at once.
 */
typedef struct {
    const char *name;
    int shortopt;
    int arg;
    int report;
    unsigned applies;
    int repeat;
    int (*set)(struct opts *o, const char *opt, const char *v, char *err);
} optdef;

static const optdef options[] = {
    {"model", 0, required_argument, -1, ALL, 0, set_model},
    {"set", 0, required_argument, -1, ALL, 1, set_set},
    {"output", 0, required_argument, -1, ALL, 0, set_output},
    {"input", 0, required_argument, -1, ALL, 0, set_input},
    {"quantity", 0, required_argument, -1, QUANTITY, 0, set_quantity},
    {"fmin", 0, required_argument, -1, GRID, 0, set_fmin},
    {"fmax", 0, required_argument, -1, GRID, 0, set_fmax},
    {"points", 0, required_argument, -1, GRID, 0, set_points},
    {"rad", 0, no_argument, -1, B(R_BODE) | B(R_RESPONSE), 1, set_rad},
    {"format", 0, required_argument, -1, ALL & ~(B(R_FIGURES) | B(R_EQUATIONS)), 0, set_format},
    {"out", 'o', required_argument, -1, ALL & ~B(R_FIGURES), 0, set_out},
    {"bode", 0, no_argument, R_BODE, 0, 1, NULL},
    {"poles", 0, no_argument, R_POLES, 0, 1, NULL},
    {"zeros", 0, no_argument, R_ZEROS, 0, 1, NULL},
    {"zpk", 0, no_argument, R_ZPK, 0, 1, NULL},
    {"tf", 0, no_argument, R_TF, 0, 1, NULL},
    {"tf-style", 0, required_argument, -1, B(R_TF), 0, set_tf_style},
    {"digits", 0, required_argument, -1, B(R_TF), 0, set_digits},
    {"check-paper", 0, no_argument, R_CHECK_PAPER, 0, 1, NULL},
    {"peaks", 0, no_argument, R_PEAKS, 0, 1, NULL},
    {"paper-peaks", 0, no_argument, R_PAPER_PEAKS, 0, 1, NULL},
    {"figures", 0, optional_argument, R_FIGURES, 0, 0, set_figures},
    {"response", 0, required_argument, R_RESPONSE, 0, 0, set_functions},
    {"response-peaks", 0, required_argument, R_RESPONSE_PEAKS, 0, 0, set_functions},
    {"equations", 0, optional_argument, R_EQUATIONS, 0, 0, set_equations},
    {"sweep", 0, required_argument, R_SWEEP, 0, 0, set_sweep},
    {"plot", 0, required_argument, -1, B(R_RESPONSE) | B(R_SWEEP) | SIGNAL | B(R_STEP), 0,
     set_plot},
    {"modes", 0, no_argument, R_MODES, 0, 1, NULL},
    {"damped", 0, no_argument, -1, B(R_MODES), 1, set_damped},
    {"impulse", 0, no_argument, R_IMPULSE, 0, 1, NULL},
    {"sine", 0, required_argument, R_SINE, 0, 0, set_sine},
    {"tmax", 0, required_argument, -1, TIME, 0, set_tmax},
    {"dt", 0, required_argument, -1, TIME, 0, set_dt},
    {"step", 0, no_argument, R_STEP, 0, 1, NULL},
    {"signal", 0, required_argument, R_SIGNAL, 0, 0, set_signal},
    {"psd", 0, required_argument, R_PSD, 0, 0, set_psd},
    {"weighting-curve", 0, required_argument, R_WEIGHTING_CURVE, 0, 0, set_weighting},
    {"weighting", 0, required_argument, -1,
     B(R_BODE) | B(R_PEAKS) | B(R_SWEEP) | B(R_FIGURES) | B(R_STEP) | B(R_IMPULSE) | B(R_SINE) |
         SIGNAL,
     0, set_weighting},
    {"evaluate", 0, no_argument, -1, SIGNAL, 1, set_evaluate},
    {"exposure", 0, required_argument, -1, SIGNAL, 0, set_positive},
    {"axis-factor", 0, required_argument, -1, SIGNAL, 0, set_positive},
    {"help", 'h', no_argument, -1, ALL, 1, NULL},
    {"version", 'V', no_argument, -1, ALL, 1, NULL}};

#define NOPTIONS (sizeof options / sizeof options[0])

/* An option as messages spell it: "--fmin", or "-o" for those with a letter. */
static void spelling(const optdef *d, char *buf, size_t len)
{
    if (d->shortopt && strcmp(d->name, "help") != 0 && strcmp(d->name, "version") != 0)
        snprintf(buf, len, "-%c", d->shortopt);
    else
        snprintf(buf, len, "--%s", d->name);
}

const char *cli_report_name(enum report r)
{
    static char names[R_COUNT][24];
    size_t i;

    for (i = 0; i < NOPTIONS; i++)
        if (options[i].report == (int)r) {
            snprintf(names[r], sizeof names[r], "--%s", options[i].name);
            return names[r];
        }
    return "--bode";
}

/* Refuses a setting that the chosen report does not use, naming both: "X:
 * only with A or B, not with C" when X belongs to a few reports, "X does
 * not apply to C" when to most of them. */
static int check_applies(const optdef *d, enum report r, char *err)
{
    char opt[32], list[400] = "";
    size_t count = 0, i, k, used = 0;

    if (d->applies & B(r))
        return TF_OK;
    spelling(d, opt, sizeof opt);
    for (i = 0; i < R_COUNT; i++)
        count += (d->applies >> i) & 1u;
    if (2 * count > R_COUNT)
        return tf_status_set(err, TF_EINPUT, "%s does not apply to %s", opt, cli_report_name(r));
    for (i = 0, k = 0; i < R_COUNT; i++) {
        if (!((d->applies >> i) & 1u))
            continue;
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s",
                                 k == 0           ? ""
                                 : k + 1 == count ? " or "
                                                  : ", ",
                                 cli_report_name((enum report)i));
        k++;
    }
    return tf_status_set(err, TF_EINPUT, "%s: only with %s, not with %s", opt, list,
                         cli_report_name(r));
}

/* Sets the defaults of every option. */
static void defaults(struct opts *o)
{
    memset(o, 0, sizeof *o);
    o->grid.fmin_hz = 0.1;
    o->grid.fmax_hz = 100.0;
    o->grid.points = 500;
    o->tmax = TF_TMAX_DEFAULT;
    o->dt = TF_DT_DEFAULT;
    o->sine.kind = TF_INPUT_SINE;
    o->sine.amp = TF_SINE_AMP_DEFAULT;
    o->sine.freq_hz = TF_SINE_FREQ_DEFAULT;
    o->report = R_BODE;
    o->weighting = TF_WEIGHT_NONE;
    o->exposure_h = TF_ISO_EXPOSURE_DEF_H;
    o->axis_k = 1.0;
}

/* Takes one option of the table (row d, its value arg or NULL). */
static int take(struct opts *o, const optdef *d, const char *arg, unsigned char *count,
                int *have_report, char *err)
{
    char opt[32];

    spelling(d, opt, sizeof opt);
    if (count[d - options]++ > 0 && d->arg != no_argument && !d->repeat)
        return tf_status_set(err, TF_EINPUT, "%s given twice", opt);
    if (d->report >= 0) {
        if (*have_report && o->report != (enum report)d->report)
            return tf_status_set(err, TF_EINPUT, "%s and %s: only one report per run",
                                 cli_report_name(o->report), opt);
        o->report = (enum report)d->report;
        *have_report = 1;
    }
    return d->set ? d->set(o, opt, arg, err) : TF_OK;
}

/* The settings of the signal reports that depend on each other: a
 * weighting and the evaluation are of acceleration, which they choose when
 * --quantity is not given; --exposure and --axis-factor are evaluate's. */
static int signal_settings(struct opts *o, char *err)
{
    int acc = o->evaluate || o->weighting != TF_WEIGHT_NONE;

    if (acc && ((o->quantity_set && o->quantity != TF_ACC) || o->quantity_all))
        return tf_status_set(err, TF_EINPUT,
                             "%s: ISO 2631-1 weightings and evaluations are of acceleration; use "
                             "--quantity acc or leave it out",
                             o->evaluate ? "--evaluate" : "--weighting");
    if (acc)
        o->quantity = TF_ACC;
    if ((o->exposure_set || o->axis_set) && !o->evaluate)
        return tf_status_set(err, TF_EINPUT, "%s: only with --evaluate",
                             o->exposure_set ? "--exposure" : "--axis-factor");
    return TF_OK;
}

/* The length of an assignment's NAME, before its '=' (all of it without). */
static size_t key_len(const char *a)
{
    const char *eq = strchr(a, '=');

    return eq != NULL ? (size_t)(eq - a) : strlen(a);
}

/* One parameter given two values: by --set twice, or by --set and the
 * --sweep that varies it (which would overwrite the --set silently). */
static int set_conflicts(const struct opts *o, char *err)
{
    size_t i, k, n;

    for (i = 0; i < o->n_sets; i++) {
        n = key_len(o->sets[i]);
        for (k = 0; k < i; k++)
            if (key_len(o->sets[k]) == n && strncmp(o->sets[k], o->sets[i], n) == 0)
                return tf_status_set(err, TF_EINPUT, "--set %.*s given twice ('%s' and '%s')",
                                     (int)n, o->sets[i], o->sets[k], o->sets[i]);
        if (o->sweep != NULL && key_len(o->sweep) == n && strncmp(o->sweep, o->sets[i], n) == 0)
            return tf_status_set(err, TF_EINPUT,
                                 "--set %s and --sweep %s: the sweep sets %.*s at each of its "
                                 "values",
                                 o->sets[i], o->sweep, (int)n, o->sets[i]);
    }
    return TF_OK;
}

/* After the options: the one argument --figures DIR and --equations STYLE
 * may take (getopt's optional arguments only take --figures=DIR), then the
 * settings that the chosen report does not use. */
static int finish(int argc, char **argv, struct opts *o, const unsigned char *count,
                  const optdef *bare, char *err)
{
    char opt[32];
    size_t i;
    int rc;

    if (bare != NULL && bare->report == (int)o->report && optind + 1 == argc) {
        spelling(bare, opt, sizeof opt);
        if ((rc = bare->set(o, opt, argv[optind++], err)) != TF_OK)
            return rc;
    }
    if (optind < argc)
        return tf_status_set(err, TF_EINPUT, "unexpected argument '%s'", argv[optind]);
    for (i = 0; i < NOPTIONS; i++)
        if (count[i] && options[i].report < 0 &&
            (rc = check_applies(&options[i], o->report, err)) != TF_OK)
            return rc;
    if (o->quantity_all && o->report != R_IMPULSE && o->report != R_SINE && o->report != R_STEP)
        return tf_status_set(err, TF_EINPUT,
                             "--quantity all: only with --impulse, --step or --sine");
    if ((rc = set_conflicts(o, err)) != TF_OK)
        return rc;
    return signal_settings(o, err);
}

int cli_parse(int argc, char **argv, struct opts *o, int *exit_now, char *err)
{
    struct option longopts[NOPTIONS + 1];
    unsigned char count[NOPTIONS];
    const optdef *bare = NULL; /* an optional-argument report given without one */
    int ch, have_report = 0, rc = TF_OK;
    size_t i;

    defaults(o);
    memset(count, 0, sizeof count);
    o->sets = calloc((size_t)argc, sizeof *o->sets);
    if (o->sets == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i < NOPTIONS; i++) {
        longopts[i].name = options[i].name;
        longopts[i].has_arg = options[i].arg;
        longopts[i].flag = NULL;
        longopts[i].val = options[i].shortopt ? options[i].shortopt : 256 + (int)i;
    }
    memset(&longopts[NOPTIONS], 0, sizeof longopts[NOPTIONS]);
    opterr = 0;
    optind = 1;
    while (rc == TF_OK && (ch = getopt_long(argc, argv, ":o:hV", longopts, NULL)) != -1) {
        const optdef *d = NULL;

        for (i = 0; i < NOPTIONS && d == NULL; i++)
            if (longopts[i].val == ch)
                d = &options[i];
        if (ch == 'h' || ch == 'V') {
            if (ch == 'h')
                usage(stdout);
            else
                printf("tfgen %s\n", TFGEN_VERSION);
            *exit_now = 1;
            return TF_OK;
        }
        if (ch == ':')
            rc = tf_status_set(err, TF_EINPUT, "option '%s' needs a value", argv[optind - 1]);
        else if (d == NULL)
            rc = tf_status_set(err, TF_EINPUT, "unknown option '%s'", argv[optind - 1]);
        else
            rc = take(o, d, optarg, count, &have_report, err);
        if (rc == TF_OK && d != NULL && d->arg == optional_argument)
            bare = optarg == NULL ? d : NULL;
    }
    return rc == TF_OK ? finish(argc, argv, o, count, bare, err) : rc;
}
