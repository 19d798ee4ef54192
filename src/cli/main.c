/* main.c: the tfgen command line: options, the analysis pipeline, output policy. */
#define _POSIX_C_SOURCE 200809L
#include "tfgen/bigmem.h"
#include "tfgen/bode.h"
#include "tfgen/quantity.h"
#include "tfgen/fastresp.h"
#include "tfgen/equations.h"
#include "tfgen/freqresp.h"
#include "tfgen/model.h"
#include "tfgen/modes.h"
#include "tfgen/outfile.h"
#include "tfgen/paper.h"
#include "tfgen/peaks.h"
#include "tfgen/printed.h"
#include "tfgen/figures.h"
#include "tfgen/report.h"
#include "tfgen/response.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"
#include "tfgen/sweep.h"
#include "tfgen/timefig.h"
#include "tfgen/timeresp.h"
#include "tfgen/tfreport.h"
#include "tfgen/zpk.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef TFGEN_VERSION
#define TFGEN_VERSION "0.1.0"
#endif

/* OpenBLAS (cblas.h declares it; the prototype is repeated here so that
 * main.c needs no BLAS header): tfgen's matrices are at most 2000 x 2000
 * and mostly tiny, where BLAS threads only add overhead and, on a shared
 * machine, oversubscribe the cores.  Large sweeps use their own threads
 * (fastresp.c). */
void openblas_set_num_threads(int num_threads);

/*
 * openblas_set_num_threads(1) does not stop the worker threads OpenBLAS's
 * library constructor already started (one per core unless
 * OPENBLAS_NUM_THREADS says otherwise), and an idle worker spins on
 * sched_yield for about its first 0.1 s: on two cores, about 0.14 s of CPU
 * taken from every run, a quarter of a 10^6-point sweep.  OpenBLAS's own
 * fork handler stops them with blas_thread_shutdown_, which tfgen calls
 * too; it is declared weak, so that a BLAS without it (or a future OpenBLAS
 * that renames it) links and runs, only with the idle workers.  A later
 * BLAS call on one thread starts none.
 */
extern int blas_thread_shutdown_(void) __attribute__((weak));

#define EXIT_CHECK 1 /* a check (--check-paper) found a difference */
#define EXIT_INPUT 2 /* usage, input or numerical error */

enum action {
    ACT_BODE,
    ACT_MODES,
    ACT_IMPULSE,
    ACT_SINE,
    ACT_POLES,
    ACT_ZEROS,
    ACT_ZPK,
    ACT_TF,
    ACT_CHECK_PAPER,
    ACT_PEAKS,
    ACT_PAPER_PEAKS,
    ACT_FIGURES,
    ACT_RESPONSE,
    ACT_RESPONSE_PEAKS,
    ACT_EQUATIONS,
    ACT_SWEEP
};

struct opts {
    const char *model_path; /* NULL: the built-in paper model */
    const char *outputs;    /* comma-separated names; NULL: the model's output line */
    const char *out_path;   /* -o FILE; NULL: standard output */
    const char **sets;      /* --set NAME=VALUE, in order */
    size_t n_sets;
    tf_quantity quantity;
    tf_format format;
    double fmin, fmax;       /* Hz */
    int fmin_set, fmax_set;  /* given on the command line (figures and peaks: else automatic) */
    const char *figures_dir; /* --figures[=DIR] or --figures DIR; NULL: plots */
    size_t points;
    int rad;          /* frequency column in rad/s */
    int damped;       /* --modes --damped: the damped modes from the poles */
    int quantity_all; /* --quantity all (time responses): disp, vel and acc */
    tf_input sine;    /* --sine AMP[,HZ] */
    double tmax, dt;  /* time responses: last sample and step, s */
    enum action action;
    int digits;           /* --digits N for --tf text; 0: the style's default */
    tf_tf_style tf_style; /* --tf-style paper|matlab|latex */
    const char *response; /* --response / --response-peaks LIST */
    tf_eq_style eq_style; /* --equations[=text|latex] */
    const char *sweep;    /* --sweep NAME=FROM:TO:N[:log] */
    const char *plot_dir; /* --plot DIR (--response, --sweep) */
};

/* What every report works from, built once from the options. */
struct job {
    tf_model *model;
    size_t *out; /* selected output masses */
    size_t p;
    tf_ss *ss;
};

static const char *const quantity_names[] = {"disp", "vel", "acc"};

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
            "                         text (default) or latex (a LaTeX document)\n"
            "  --sweep NAME=FROM:TO:N[:log]\n"
            "                         each output's resonance peaks at N values of a parameter\n"
            "                         (NAME as for --set), linear or log spacing\n"
            "  --plot DIR             with --response or --sweep: also write gnuplot scripts\n"
            "                         and data of the report into DIR\n"
            "\n"
            "  --modes                undamped natural frequencies (Hz, rad/s) and mode shapes\n"
            "                         (max |component| = 1); with --damped, the damped modes\n"
            "                         (natural frequency, damping ratio) from the poles\n"
            "  --impulse              time response to a unit force impulse (1 N s) at the\n"
            "                         force mass\n"
            "  --sine AMP[,HZ]        time response from rest to AMP sin(2 pi HZ t) N at the\n"
            "                         force mass (HZ default 5)\n"
            "\n"
            "Time responses (samples t = 0, dt, ..., tmax, exact by the matrix exponential):\n"
            "  --tmax S               last sample, a multiple of --dt (default 2)\n"
            "  --dt S                 time step (default 0.001)\n"
            "\n"
            "Model and outputs:\n"
            "  --model FILE           read the model netlist from FILE\n"
            "  --set NAME=VALUE       override a parameter: mass.NAME=KG, link.NAME.k=K,\n"
            "                         link.NAME.c=C (k, c in the model's units); repeatable\n"
            "  --output LIST          comma-separated output masses (default: the model's\n"
            "                         output line)\n"
            "  --quantity Q           disp (default), vel or acc of the outputs; all (the three)\n"
            "                         for --impulse and --sine\n"
            "\n"
            "Frequency grid (log-spaced, both ends included):\n"
            "  --fmin HZ              lowest frequency, > 0 (default 0.1)\n"
            "  --fmax HZ              highest frequency (default 100)\n"
            "  --points N             number of frequencies (default 500)\n"
            "  --rad                  print frequencies in rad/s instead of Hz\n"
            "\n"
            "Transfer-function forms (--tf):\n"
            "  --tf-style S           paper (default: 0.067 s^22 + 1148 s^21 + ...), matlab\n"
            "                         (num = [...]; den = [...];) or latex, in --format text\n"
            "  --digits N             significant digits, 1-17 (default 4; matlab 17)\n"
            "\n"
            "Output:\n"
            "  --format F             text (default, gnuplot-ready), tsv, csv or json\n"
            "  -o, --out FILE         write to FILE (atomically) instead of standard output\n"
            "  -h, --help             print this help and exit\n"
            "  -V, --version          print the version and exit\n"
            "\n"
            "Exit status: 0 success, 1 a check found a difference, 2 usage, input or\n"
            "numerical error.\n");
}

/* Parses a number option with an end-pointer check that quotes the bad text. */
static int parse_double(const char *opt, const char *text, double *v, char *err)
{
    char *end;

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
    if (text[0] == '-' || text[0] == '+')
        return tf_status_set(err, TF_EINPUT, "%s: expected a positive integer, got '%s'", opt,
                             text);
    u = strtoull(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE)
        return tf_status_set(err, TF_EINPUT, "%s: expected a positive integer, got '%s'", opt,
                             text);
    *v = (size_t)u;
    return TF_OK;
}

/* Parses --sine AMP[,HZ]; HZ defaults to TF_SINE_FREQ_DEFAULT. */
static int parse_sine(const char *text, tf_input *in, char *err)
{
    char *end;

    errno = 0;
    in->kind = TF_INPUT_SINE;
    in->amp = strtod(text, &end);
    in->freq_hz = TF_SINE_FREQ_DEFAULT;
    if (end == text || errno == ERANGE || !isfinite(in->amp) || (*end != '\0' && *end != ','))
        return tf_status_set(err, TF_EINPUT, "--sine: expected AMP[,HZ], got '%s'", text);
    if (*end == ',') {
        const char *f = end + 1;

        in->freq_hz = strtod(f, &end);
        if (end == f || *end != '\0' || errno == ERANGE ||
            !(isfinite(in->freq_hz) && in->freq_hz > 0.0))
            return tf_status_set(err, TF_EINPUT, "--sine: expected AMP,HZ with HZ > 0, got '%s'",
                                 text);
    }
    return TF_OK;
}

static int parse_quantity(const char *text, tf_quantity *q, char *err)
{
    size_t i;

    for (i = 0; i < 3; i++)
        if (strcmp(text, quantity_names[i]) == 0) {
            *q = (tf_quantity)i;
            return TF_OK;
        }
    return tf_status_set(err, TF_EINPUT, "--quantity: expected disp, vel or acc, got '%s'", text);
}

enum {
    OPT_MODEL = 256,
    OPT_MODES,
    OPT_DAMPED,
    OPT_IMPULSE,
    OPT_SINE,
    OPT_TMAX,
    OPT_DT,
    OPT_POLES,
    OPT_ZEROS,
    OPT_ZPK,
    OPT_TF,
    OPT_TF_STYLE,
    OPT_DIGITS,
    OPT_CHECK_PAPER,
    OPT_SET,
    OPT_OUTPUT,
    OPT_QUANTITY,
    OPT_FMIN,
    OPT_FMAX,
    OPT_POINTS,
    OPT_RAD,
    OPT_FORMAT,
    OPT_BODE,
    OPT_PEAKS,
    OPT_PAPER_PEAKS,
    OPT_FIGURES,
    OPT_RESPONSE,
    OPT_RESPONSE_PEAKS,
    OPT_EQUATIONS,
    OPT_SWEEP,
    OPT_PLOT
};

static const struct option long_options[] = {
    {"model", required_argument, NULL, OPT_MODEL},
    {"set", required_argument, NULL, OPT_SET},
    {"output", required_argument, NULL, OPT_OUTPUT},
    {"quantity", required_argument, NULL, OPT_QUANTITY},
    {"fmin", required_argument, NULL, OPT_FMIN},
    {"fmax", required_argument, NULL, OPT_FMAX},
    {"points", required_argument, NULL, OPT_POINTS},
    {"rad", no_argument, NULL, OPT_RAD},
    {"format", required_argument, NULL, OPT_FORMAT},
    {"out", required_argument, NULL, 'o'},
    {"bode", no_argument, NULL, OPT_BODE},
    {"poles", no_argument, NULL, OPT_POLES},
    {"zeros", no_argument, NULL, OPT_ZEROS},
    {"zpk", no_argument, NULL, OPT_ZPK},
    {"tf", no_argument, NULL, OPT_TF},
    {"tf-style", required_argument, NULL, OPT_TF_STYLE},
    {"digits", required_argument, NULL, OPT_DIGITS},
    {"check-paper", no_argument, NULL, OPT_CHECK_PAPER},
    {"peaks", no_argument, NULL, OPT_PEAKS},
    {"modes", no_argument, NULL, OPT_MODES},
    {"damped", no_argument, NULL, OPT_DAMPED},
    {"impulse", no_argument, NULL, OPT_IMPULSE},
    {"sine", required_argument, NULL, OPT_SINE},
    {"tmax", required_argument, NULL, OPT_TMAX},
    {"dt", required_argument, NULL, OPT_DT},
    {"paper-peaks", no_argument, NULL, OPT_PAPER_PEAKS},
    {"figures", optional_argument, NULL, OPT_FIGURES},
    {"response", required_argument, NULL, OPT_RESPONSE},
    {"response-peaks", required_argument, NULL, OPT_RESPONSE_PEAKS},
    {"equations", optional_argument, NULL, OPT_EQUATIONS},
    {"sweep", required_argument, NULL, OPT_SWEEP},
    {"plot", required_argument, NULL, OPT_PLOT},
    {"help", no_argument, NULL, 'h'},
    {"version", no_argument, NULL, 'V'},
    {NULL, 0, NULL, 0}};

/* Records a report option; two different reports in one run are refused. */
static int set_action(struct opts *o, int *have, enum action a, const char *name, char *err)
{
    if (*have && o->action != a)
        return tf_status_set(err, TF_EINPUT, "%s: only one report per run", name);
    o->action = a;
    *have = 1;
    return TF_OK;
}

/* Returns TF_OK and fills o, or an error; *exit_now is set for --help/--version. */
static int parse_options(int argc, char **argv, struct opts *o, int *exit_now, char *err)
{
    int ch, have_action = 0, rc = TF_OK;

    memset(o, 0, sizeof *o);
    o->fmin = 0.1;
    o->fmax = 100.0;
    o->points = 500;
    o->tmax = TF_TMAX_DEFAULT;
    o->dt = TF_DT_DEFAULT;
    o->sine.kind = TF_INPUT_SINE;
    o->sine.amp = TF_SINE_AMP_DEFAULT;
    o->sine.freq_hz = TF_SINE_FREQ_DEFAULT;
    o->sets = calloc((size_t)argc, sizeof *o->sets);
    if (o->sets == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    opterr = 0;
    optind = 1;
    while (rc == TF_OK && (ch = getopt_long(argc, argv, ":o:hV", long_options, NULL)) != -1) {
        switch (ch) {
        case OPT_MODEL:
            o->model_path = optarg;
            break;
        case OPT_SET:
            o->sets[o->n_sets++] = optarg;
            break;
        case OPT_OUTPUT:
            o->outputs = optarg;
            break;
        case OPT_QUANTITY:
            if (strcmp(optarg, "all") == 0)
                o->quantity_all = 1;
            else
                rc = parse_quantity(optarg, &o->quantity, err);
            break;
        case OPT_FMIN:
            rc = parse_double("--fmin", optarg, &o->fmin, err);
            o->fmin_set = 1;
            break;
        case OPT_FMAX:
            rc = parse_double("--fmax", optarg, &o->fmax, err);
            o->fmax_set = 1;
            break;
        case OPT_POINTS:
            rc = parse_size("--points", optarg, &o->points, err);
            break;
        case OPT_RAD:
            o->rad = 1;
            break;
        case OPT_FORMAT:
            if (tf_format_parse(optarg, &o->format) != TF_OK)
                rc = tf_status_set(err, TF_EINPUT,
                                   "--format: expected text, tsv, csv or json, got '%s'", optarg);
            break;
        case 'o':
            o->out_path = optarg;
            break;
        case OPT_BODE:
            rc = set_action(o, &have_action, ACT_BODE, "--bode", err);
            break;
        case OPT_POLES:
            rc = set_action(o, &have_action, ACT_POLES, "--poles", err);
            break;
        case OPT_ZEROS:
            rc = set_action(o, &have_action, ACT_ZEROS, "--zeros", err);
            break;
        case OPT_ZPK:
            rc = set_action(o, &have_action, ACT_ZPK, "--zpk", err);
            break;
        case OPT_TF:
            rc = set_action(o, &have_action, ACT_TF, "--tf", err);
            break;
        case OPT_CHECK_PAPER:
            rc = set_action(o, &have_action, ACT_CHECK_PAPER, "--check-paper", err);
            break;
        case OPT_TF_STYLE:
            if (tf_tfreport_style_parse(optarg, &o->tf_style) != TF_OK)
                rc = tf_status_set(err, TF_EINPUT,
                                   "--tf-style: expected paper, matlab or latex, got '%s'", optarg);
            break;
        case OPT_DIGITS: {
            size_t d = 0;

            rc = parse_size("--digits", optarg, &d, err);
            if (rc == TF_OK && (d < 1 || d > 17))
                rc = tf_status_set(err, TF_EINPUT, "--digits: expected 1 to 17, got '%s'", optarg);
            o->digits = (int)d;
            break;
        }
        case OPT_PEAKS:
            rc = set_action(o, &have_action, ACT_PEAKS, "--peaks", err);
            break;
        case OPT_PAPER_PEAKS:
            rc = set_action(o, &have_action, ACT_PAPER_PEAKS, "--paper-peaks", err);
            break;
        case OPT_FIGURES:
            rc = set_action(o, &have_action, ACT_FIGURES, "--figures", err);
            o->figures_dir = optarg;
            break;
        case OPT_RESPONSE:
        case OPT_RESPONSE_PEAKS:
            rc = set_action(o, &have_action, ch == OPT_RESPONSE ? ACT_RESPONSE : ACT_RESPONSE_PEAKS,
                            ch == OPT_RESPONSE ? "--response" : "--response-peaks", err);
            o->response = optarg;
            break;
        case OPT_SWEEP:
            rc = set_action(o, &have_action, ACT_SWEEP, "--sweep", err);
            o->sweep = optarg;
            break;
        case OPT_PLOT:
            o->plot_dir = optarg;
            break;
        case OPT_EQUATIONS:
            rc = set_action(o, &have_action, ACT_EQUATIONS, "--equations", err);
            if (rc == TF_OK && optarg && tf_equations_style_parse(optarg, &o->eq_style) != TF_OK)
                rc = tf_status_set(err, TF_EINPUT, "--equations: expected text or latex, got '%s'",
                                   optarg);
            break;
        case OPT_MODES:
            rc = set_action(o, &have_action, ACT_MODES, "--modes", err);
            break;
        case OPT_DAMPED:
            o->damped = 1;
            break;
        case OPT_IMPULSE:
            rc = set_action(o, &have_action, ACT_IMPULSE, "--impulse", err);
            break;
        case OPT_SINE:
            if ((rc = parse_sine(optarg, &o->sine, err)) == TF_OK)
                rc = set_action(o, &have_action, ACT_SINE, "--sine", err);
            break;
        case OPT_TMAX:
            rc = parse_double("--tmax", optarg, &o->tmax, err);
            break;
        case OPT_DT:
            rc = parse_double("--dt", optarg, &o->dt, err);
            break;
        case 'h':
            usage(stdout);
            *exit_now = 1;
            return TF_OK;
        case 'V':
            printf("tfgen %s\n", TFGEN_VERSION);
            *exit_now = 1;
            return TF_OK;
        case ':':
            rc = tf_status_set(err, TF_EINPUT, "option '%s' needs a value", argv[optind - 1]);
            break;
        default:
            rc = tf_status_set(err, TF_EINPUT, "unknown option '%s'", argv[optind - 1]);
            break;
        }
    }
    /* --figures DIR: getopt's optional arguments only take --figures=DIR,
     * so a single non-option argument is the directory too. */
    if (rc == TF_OK && o->action == ACT_FIGURES && o->figures_dir == NULL && optind + 1 == argc)
        o->figures_dir = argv[optind++];
    if (rc == TF_OK && optind < argc)
        rc = tf_status_set(err, TF_EINPUT, "unexpected argument '%s'", argv[optind]);
    if (rc == TF_OK && o->plot_dir != NULL && o->action != ACT_RESPONSE && o->action != ACT_SWEEP)
        rc = tf_status_set(err, TF_EINPUT, "--plot: only with --response or --sweep");
    if (rc == TF_OK && o->action == ACT_EQUATIONS && o->format != TF_FMT_TEXT)
        rc = tf_status_set(err, TF_EINPUT,
                           "--equations: --format does not apply (text, or "
                           "--equations=latex)");
    if (rc == TF_OK && o->damped && o->action != ACT_MODES)
        rc = tf_status_set(err, TF_EINPUT, "--damped: only with --modes");
    if (rc == TF_OK && o->quantity_all && o->action != ACT_IMPULSE && o->action != ACT_SINE)
        rc = tf_status_set(err, TF_EINPUT, "--quantity all: only with --impulse or --sine");
    if (rc == TF_OK && o->action == ACT_FIGURES && o->out_path != NULL)
        rc = tf_status_set(err, TF_EINPUT,
                           "--figures writes files into its directory; -o does "
                           "not apply");
    return rc;
}

/* Resolves the --output list (or the model's output line) to mass indices
 * and refuses masses that no link path joins to the force mass. */
static int select_outputs(const struct opts *o, struct job *j, char *err)
{
    const tf_model *m = j->model;
    unsigned char *reach = malloc(m->n_mass);
    char names[400];
    int rc = TF_OK;
    size_t i, k;

    j->out = malloc(m->n_mass * sizeof *j->out);
    if (reach == NULL || j->out == NULL) {
        free(reach);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    j->p = 0;
    if (o->outputs == NULL) {
        memcpy(j->out, m->output, m->n_output * sizeof *j->out);
        j->p = m->n_output;
    } else {
        const char *s = o->outputs;

        while (rc == TF_OK) {
            const char *e = strchr(s, ',');
            size_t len = e ? (size_t)(e - s) : strlen(s);
            char name[TF_NAMELEN];
            size_t idx;

            if (len == 0 || len >= TF_NAMELEN) {
                rc = tf_status_set(err, TF_EINPUT, "--output: bad list '%s'", o->outputs);
                break;
            }
            memcpy(name, s, len);
            name[len] = '\0';
            if (tf_model_find_mass(m, name, &idx) != TF_OK) {
                tf_model_mass_list(m, names, sizeof names);
                rc = tf_status_set(err, TF_EINPUT, "--output: unknown mass '%s' (valid: %s)", name,
                                   names);
                break;
            }
            for (k = 0; k < j->p; k++)
                if (j->out[k] == idx)
                    break;
            if (k < j->p) {
                rc = tf_status_set(err, TF_EINPUT, "--output: '%s' listed twice", name);
                break;
            }
            if (j->p == m->n_mass)
                break;
            j->out[j->p++] = idx;
            if (e == NULL)
                break;
            s = e + 1;
        }
    }
    if (rc == TF_OK) {
        tf_model_reach(m, m->force, reach);
        for (i = 0; i < j->p; i++) {
            char where[300];

            if (reach[j->out[i]])
                continue;
            if (o->outputs)
                snprintf(where, sizeof where, "--output");
            else
                snprintf(where, sizeof where, "%s:%u", m->source, m->output_line);
            rc = tf_status_set(err, TF_EINPUT,
                               "%s: output '%s' is not joined to the force mass '%s' by any "
                               "link: its response is identically zero",
                               where, m->mass[j->out[i]].name, m->mass[m->force].name);
            break;
        }
    }
    free(reach);
    return rc;
}

/* Warns (stderr) about masses that the force cannot move. */
static void warn_unreached(const tf_model *m)
{
    unsigned char *reach = malloc(m->n_mass);
    size_t i, count = 0;

    if (reach == NULL)
        return;
    tf_model_reach(m, m->force, reach);
    for (i = 0; i < m->n_mass; i++)
        if (!reach[i]) {
            if (count++ == 0)
                fprintf(stderr,
                        "tfgen: note: %s: not joined to the force mass '%s', so not moved "
                        "by it:",
                        m->source, m->mass[m->force].name);
            fprintf(stderr, " %s", m->mass[i].name);
        }
    if (count)
        fputc('\n', stderr);
    free(reach);
}

static int load_job(const struct opts *o, struct job *j, char *err)
{
    size_t i;
    int rc;

    memset(j, 0, sizeof *j);
    rc = o->model_path ? tf_model_read(o->model_path, &j->model, err)
                       : tf_model_builtin(&j->model, err);
    if (rc != TF_OK)
        return rc;
    for (i = 0; i < o->n_sets; i++)
        if ((rc = tf_model_set(j->model, o->sets[i], err)) != TF_OK)
            return rc;
    if ((rc = select_outputs(o, j, err)) != TF_OK)
        return rc;
    warn_unreached(j->model);
    /* Reports name their model by its source: say what --set changed, now
     * that no message needs the bare file name for FILE:LINE any more. */
    for (i = 0; i < o->n_sets; i++) {
        char *src = j->model->source;
        size_t used = strlen(src), room = sizeof j->model->source - used;

        if ((size_t)snprintf(src + used, room, "%s--set %s", i ? ", " : " with ", o->sets[i]) >=
            room)
            strcpy(src + sizeof j->model->source - 4, "...");
    }
    return tf_ss_build(j->model, j->out, j->p, &j->ss, err);
}

static void free_job(struct job *j)
{
    tf_ss_free(j->ss);
    free(j->out);
    tf_model_free(j->model);
}

static const char *out_name(const struct job *j, size_t k)
{
    return j->model->mass[j->out[k]].name;
}

/* The Bode table: frequency, then gain (dB) and unwrapped phase per output
 * (bode.h).  Every frequency is evaluated before the first row is written,
 * so a numerical error leaves no partial table behind. */
static int run_bode(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    size_t nf = o->points, p = j->p, ncol = 1 + 2 * p, k, r;
    double *f = tf_bigmem_alloc(nf * sizeof *f), *w = tf_bigmem_alloc(nf * sizeof *w);
    double *table = tf_bigmem_alloc(nf * ncol * sizeof *table);
    tf_column *cols = malloc(ncol * sizeof *cols);
    char(*names)[TF_NAMELEN + 16] = malloc(ncol * sizeof *names);
    const char **outs = malloc(p * sizeof *outs);
    tf_bode *bd = NULL;
    tf_table *t = NULL;
    int rc;

    if (!f || !w || !table || !cols || !names || !outs) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nf);
        goto done;
    }
    if ((rc = tf_freqresp_grid(o->fmin, o->fmax, nf, f, err)) != TF_OK)
        goto done;
    for (r = 0; r < nf; r++) {
        w[r] = 2.0 * M_PI * f[r];
        table[r * ncol] = o->rad ? w[r] : f[r];
    }
    for (k = 0; k < p; k++)
        outs[k] = out_name(j, k);
    /* The factored form, checked against the Hessenberg solve on the grid's
     * range, gives the response and the continuous reference phase; without
     * it the phase is unwrapped point to point. */
    if ((rc = tf_bode_alloc(j->ss, o->quantity, w[0], w[nf - 1], TF_BODE_FAST, outs, &bd, err)) !=
        TF_OK)
        goto done;
    if (!tf_bode_anchored(bd))
        fprintf(stderr, "tfgen: note: %s; phase unwrapped from the lowest frequency\n",
                tf_bode_note(bd));
    if ((rc = tf_bode_eval(bd, w, nf, table + 1, ncol, err)) != TF_OK)
        goto done;
    cols[0].name = o->rad ? "freq_rad_s" : "freq_hz";
    cols[0].type = TF_COL_NUM;
    for (k = 0; k < p; k++) {
        snprintf(names[1 + 2 * k], sizeof names[0], "%s_mag_db", out_name(j, k));
        snprintf(names[2 + 2 * k], sizeof names[0], "%s_phase_deg", out_name(j, k));
        cols[1 + 2 * k].name = names[1 + 2 * k];
        cols[2 + 2 * k].name = names[2 + 2 * k];
        cols[1 + 2 * k].type = cols[2 + 2 * k].type = TF_COL_NUM;
    }
    if ((rc = tf_table_begin(fp, o->format, "bode", cols, ncol, &t, err)) != TF_OK)
        goto done;
    tf_table_note(t, "model %s; force at '%s'; %s response to the force, in %s", j->model->source,
                  j->model->mass[j->model->force].name, tf_quantity_name(o->quantity),
                  tf_quantity_per_force(o->quantity));
    tf_table_note(t,
                  "%zu frequencies from %g Hz to %g Hz, log-spaced; gain in dB, phase in "
                  "degrees (unwrapped, anchored at the low-frequency asymptote)",
                  nf, o->fmin, o->fmax);
    tf_table_note(t, "%s", tf_bode_note(bd));
    rc = tf_table_numeric_rows(t, table, nf, err);
    rc = tf_table_close(t, rc, err);
done:
    tf_bode_free(bd);
    tf_bigmem_free(f);
    tf_bigmem_free(w);
    tf_bigmem_free(table);
    free(cols);
    free(names);
    free(outs);
    return rc;
}

/* Resonance peaks (peaks.h); --fmin/--fmax only when given, else automatic. */
static int run_peaks(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_peaks_opts po;

    po.quantity = o->quantity;
    po.fmin_hz = o->fmin_set ? o->fmin : 0.0;
    po.fmax_hz = o->fmax_set ? o->fmax : 0.0;
    po.points = o->points;
    po.format = o->format;
    return tf_peaks_report(fp, j->model, j->ss, &po, err);
}

/* --poles, --zeros, --zpk and --tf: the factored and the coefficient forms. */
static int run_tf(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    const char **names = malloc(j->p * sizeof *names);
    const char *src = j->model->source;
    double *f = NULL, *w = NULL, worst = 0.0;
    tf_zpk *z = NULL;
    size_t i, nf = o->points;
    int rc, digits = o->digits ? o->digits : o->tf_style == TF_STYLE_MATLAB ? 17 : 4;

    if (names == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i < j->p; i++)
        names[i] = out_name(j, i);
    if ((rc = tf_zpk_build(j->ss, o->quantity, &z, err)) != TF_OK)
        goto done;
    if (o->action == ACT_POLES) {
        rc = tf_tfreport_poles(fp, o->format, z, src, err);
    } else if (o->action == ACT_ZEROS) {
        rc = tf_tfreport_zeros(fp, o->format, z, names, src, err);
    } else if (o->action == ACT_ZPK) {
        rc = tf_tfreport_zpk(fp, o->format, z, names, src, err);
    } else {
        /* The self-check runs on the Bode grid (--fmin, --fmax, --points). */
        f = malloc(nf * sizeof *f);
        w = malloc(nf * sizeof *w);
        if (f == NULL || w == NULL) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nf);
            goto done;
        }
        if ((rc = tf_freqresp_grid(o->fmin, o->fmax, nf, f, err)) != TF_OK)
            goto done;
        for (i = 0; i < nf; i++)
            w[i] = 2.0 * M_PI * f[i];
        rc = tf_tfreport_tf(fp, o->format, o->tf_style, digits, j->ss, z, names, src, w, nf, &worst,
                            err);
        if (rc == TF_OK && worst > TF_COEFF_WARN)
            fprintf(stderr,
                    "tfgen: warning: the coefficient form is ill-conditioned for this "
                    "model (self-check error %.2g > %.0g); use --zpk\n",
                    worst, TF_COEFF_WARN);
        else if (rc == TF_OK && (o->format == TF_FMT_TSV || o->format == TF_FMT_CSV))
            fprintf(stderr,
                    "tfgen: note: self-check: the coefficient form reproduces the "
                    "state-space response to %.2g\n",
                    worst);
    }
done:
    tf_zpk_free(z);
    free(names);
    free(f);
    free(w);
    return rc;
}

/* --check-paper: -1 (exit status 1) when a printed coefficient differs. */
static int run_check_paper(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    char summary[200];
    size_t differ = 0;
    int rc;

    if (o->quantity != TF_DISP)
        return tf_status_set(err, TF_EINPUT,
                             "--check-paper: the paper prints displacement "
                             "transfer functions; drop --quantity");
    rc = tf_tfreport_check_paper(fp, o->format, j->model, summary, sizeof summary, &differ, err);
    if (rc != TF_OK)
        return rc;
    if (differ > 0) {
        fprintf(stderr, "tfgen: check-paper failed: %s (rows with status 'differ')\n", summary);
        return -1;
    }
    if (o->format == TF_FMT_TSV || o->format == TF_FMT_CSV)
        fprintf(stderr, "tfgen: %s\n", summary);
    return TF_OK;
}

/* Biodynamic response functions (response.h) of the model on the --fmin/--fmax
 * grid; the transmissibility goes to each selected output. */
static int run_response(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_response_opts ro;
    int rc;

    memset(&ro, 0, sizeof ro);
    if ((rc = tf_response_parse_list(o->response, ro.kind, &ro.nkind, err)) != TF_OK)
        return rc;
    ro.fmin_hz = o->fmin;
    ro.fmax_hz = o->fmax;
    ro.points = o->points;
    ro.rad = o->rad;
    ro.format = o->format;
    ro.plot_dir = o->plot_dir;
    if (o->action == ACT_RESPONSE_PEAKS)
        return tf_response_peaks_report(fp, j->model, j->out, j->p, &ro, err);
    return tf_response_report(fp, j->model, j->out, j->p, &ro, err);
}

/* Peaks of the model beside those of the printed coefficients (printed.h). */
static int run_paper_peaks(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_peaks_opts po;
    tf_paper *pp = NULL;
    int rc;

    po.quantity = o->quantity;
    po.fmin_hz = o->fmin_set ? o->fmin : 0.0;
    po.fmax_hz = o->fmax_set ? o->fmax : 0.0;
    po.points = o->points;
    po.format = o->format;
    if ((rc = tf_paper_builtin(&pp, err)) == TF_OK)
        rc = tf_printed_report(fp, j->model, j->ss, pp, &po, err);
    tf_paper_free(pp);
    return rc;
}

/* Figures 20-23 as gnuplot scripts and data (figures.h); says how to render. */
static int run_figures(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    const char *dir = o->figures_dir ? o->figures_dir : "plots";
    tf_figures_opts fo;
    tf_timefig_opts to;
    tf_gpfiles *fs = NULL;
    tf_paper *pp = NULL;
    size_t n = 0;
    int rc;

    fo.quantity = o->quantity;
    fo.fmin_hz = o->fmin_set ? o->fmin : 0.0;
    fo.fmax_hz = o->fmax_set ? o->fmax : 0.0;
    fo.points = o->points;
    to.tmax = o->tmax;
    to.dt = o->dt;
    to.sine = o->sine;
    /* The time span is checked before any figure file is written. */
    if ((rc = tf_timeresp_samples(o->tmax, o->dt, &n, err)) != TF_OK)
        return rc;
    if ((rc = tf_paper_builtin(&pp, err)) != TF_OK)
        return rc;
    fo.paper = pp;
    /* Figures 20-23, then 32-43 and the mode shapes (timefig.h), all renamed
     * into place together: a run that fails leaves none of them. */
    if ((rc = tf_gpfiles_alloc(dir, &fs, err)) == TF_OK &&
        (rc = tf_figures_write(fs, j->model, j->ss, &fo, err)) == TF_OK &&
        (rc = tf_timefig_write(fs, j->model, j->out, j->p, &to, err)) == TF_OK) {
        n = tf_gpfiles_count(fs);
        rc = tf_gpfiles_commit(fs, err);
        fs = NULL;
    }
    tf_gpfiles_abort(fs);
    tf_paper_free(pp);
    if (rc == TF_OK)
        fprintf(fp,
                "tfgen: %zu files written to %s/; render with: cd %s && gnuplot "
                "fig20_bode.gp (term=\"pdfcairo\" or \"svg\" via gnuplot -e)\n",
                n, dir, dir);
    return rc;
}

/* --modes: the undamped modes, or with --damped the damped modes (modes.h). */
static int run_modes(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_modes *md = NULL;
    int rc;

    if (o->damped)
        return tf_modes_write_damped(fp, o->format, j->model, j->ss, err);
    if ((rc = tf_modes_build(j->model, j->ss, &md, err)) == TF_OK)
        rc = tf_modes_write(fp, o->format, j->model, md, err);
    tf_modes_free(md);
    return rc;
}

/* --impulse, --sine: the outputs at t = 0, dt, ..., tmax (timeresp.h). */
static int run_time(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_input in = o->sine;
    size_t ns;
    int rc;

    in.kind = o->action == ACT_SINE ? TF_INPUT_SINE : TF_INPUT_IMPULSE;
    if ((rc = tf_timeresp_samples(o->tmax, o->dt, &ns, err)) != TF_OK)
        return rc;
    return tf_timeresp_write(fp, o->format, j->model, j->ss, &in, o->tmax, ns,
                             o->quantity_all ? TF_TIME_ALL_QUANTITIES : 1u << o->quantity, err);
}

/* --sweep: the peaks of each output at every value of one parameter (sweep.h),
 * searched on the --fmin/--fmax grid. */
static int run_sweep(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_sweep_opts so;
    int rc;

    memset(&so, 0, sizeof so);
    if ((rc = tf_sweep_parse(o->sweep, &so.spec, err)) != TF_OK)
        return rc;
    so.quantity = o->quantity;
    so.fmin_hz = o->fmin;
    so.fmax_hz = o->fmax;
    so.points = o->points;
    so.format = o->format;
    so.plot_dir = o->plot_dir;
    return tf_sweep_report(fp, j->model, j->out, j->p, &so, err);
}

/* Runs the chosen report into fp; returns a status, or -1 for a failed check. */
static int run(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    switch (o->action) {
    case ACT_BODE:
        return run_bode(o, j, fp, err);
    case ACT_MODES:
        return run_modes(o, j, fp, err);
    case ACT_IMPULSE:
    case ACT_SINE:
        return run_time(o, j, fp, err);
    case ACT_POLES:
    case ACT_ZEROS:
    case ACT_ZPK:
    case ACT_TF:
        return run_tf(o, j, fp, err);
    case ACT_CHECK_PAPER:
        return run_check_paper(o, j, fp, err);
    case ACT_PEAKS:
        return run_peaks(o, j, fp, err);
    case ACT_PAPER_PEAKS:
        return run_paper_peaks(o, j, fp, err);
    case ACT_FIGURES:
        return run_figures(o, j, fp, err);
    case ACT_RESPONSE:
    case ACT_RESPONSE_PEAKS:
        return run_response(o, j, fp, err);
    case ACT_EQUATIONS:
        return tf_equations_write(fp, j->model, o->eq_style, err);
    case ACT_SWEEP:
        return run_sweep(o, j, fp, err);
    }
    return tf_status_set(err, TF_EINPUT, "no report");
}

int main(int argc, char **argv)
{
    struct opts o;
    struct job j;
    char err[TF_ERRLEN] = "";
    tf_outfile *of = NULL;
    FILE *fp = stdout;
    int exit_now = 0, rc, werr;

    openblas_set_num_threads(1);
    if (blas_thread_shutdown_ != NULL)
        blas_thread_shutdown_();
    rc = parse_options(argc, argv, &o, &exit_now, err);
    if (rc != TF_OK) {
        fprintf(stderr, "tfgen: %s\n", err);
        usage(stderr);
        free(o.sets);
        return EXIT_INPUT;
    }
    if (exit_now) {
        free(o.sets);
        return fflush(stdout) == 0 ? EXIT_SUCCESS : EXIT_INPUT;
    }
    rc = load_job(&o, &j, err);
    if (rc == TF_OK && o.out_path != NULL && (rc = tf_outfile_open(o.out_path, &of, err)) == TF_OK)
        fp = tf_outfile_stream(of);
    if (rc == TF_OK)
        rc = run(&o, &j, fp, err);
    werr = errno; /* why the last write failed, if one did */
    if (of != NULL) {
        if (rc == TF_OK || rc == -1) {
            int crc = tf_outfile_commit(of, err);

            if (crc != TF_OK)
                rc = crc;
        } else {
            tf_outfile_abort(of);
        }
    } else if (rc == TF_OK || rc == -1 || (rc == TF_EIO && ferror(stdout))) {
        /* A report stops at its first failed write (TF_EIO, "write error"):
         * say why, from the errno of that write or of the final flush. */
        if (fflush(stdout) != 0)
            werr = errno;
        if (ferror(stdout)) {
            /* A reader that went away (tfgen ... | head) is not an error to shout about. */
            if (werr == EPIPE) {
                rc = TF_EIO;
                err[0] = '\0';
            } else {
                rc = tf_status_set(err, TF_EIO, "cannot write standard output: %s", strerror(werr));
            }
        }
    }
    free_job(&j);
    free(o.sets);
    if (rc == -1)
        return EXIT_CHECK;
    if (rc != TF_OK) {
        if (err[0] != '\0')
            fprintf(stderr, "tfgen: %s\n", err);
        return EXIT_INPUT;
    }
    return EXIT_SUCCESS;
}
