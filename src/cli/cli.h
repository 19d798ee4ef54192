/* cli.h: what the command line's files share: the parsed options, the job, the runners. */
#ifndef TFGEN_CLI_H
#define TFGEN_CLI_H

#include <stdio.h>

#include "tfgen/bode.h"
#include "tfgen/drive.h"
#include "tfgen/equations.h"
#include "tfgen/model.h"
#include "tfgen/report.h"
#include "tfgen/ss.h"
#include "tfgen/tfreport.h"
#include "tfgen/timeresp.h"
#include "tfgen/zpk.h"
#include "tfgen/weighting.h"

#define EXIT_CHECK 1 /* a check (--check-paper) found a difference */
#define EXIT_INPUT 2 /* usage, input or numerical error */

/* The reports, one per run; R_BODE when none is given. */
enum report {
    R_BODE,
    R_POLES,
    R_ZEROS,
    R_ZPK,
    R_TF,
    R_CHECK_PAPER,
    R_PEAKS,
    R_PAPER_PEAKS,
    R_FIGURES,
    R_RESPONSE,
    R_RESPONSE_PEAKS,
    R_EQUATIONS,
    R_SWEEP,
    R_MODES,
    R_IMPULSE,
    R_SINE,
    R_STEP,            /* signal.c: a unit step of the input */
    R_SIGNAL,          /* signal.c: --signal FILE */
    R_PSD,             /* signal.c: --psd FILE */
    R_WEIGHTING_CURVE, /* signal.c: --weighting-curve W */
    R_COUNT
};

struct opts {
    const char *model_path; /* NULL: the built-in paper model */
    const char *outputs;    /* comma-separated names; NULL: the model's output line */
    const char *input;      /* --input force:MASS|motion:MASS|motion:ground; NULL: the model's */
    const char *out_path;   /* -o FILE; NULL: standard output */
    int out_retractable;    /* what a failed report wrote is withdrawn (outfile.h) */
    const char **sets;      /* --set NAME=VALUE, in order */
    size_t n_sets;
    tf_quantity quantity;
    int quantity_all; /* --quantity all (time responses): disp, vel and acc */
    tf_format format;
    tf_grid grid;            /* --fmin, --fmax, --points, --rad */
    int fmin_set, fmax_set;  /* given (peaks and figures: else automatic) */
    const char *figures_dir; /* --figures[=DIR] or --figures DIR; NULL: plots */
    int damped;              /* --modes --damped: the damped modes from the poles */
    tf_input sine;           /* --sine AMP[,HZ] */
    double tmax, dt;         /* time responses: last sample and step, s */
    enum report report;
    int digits;           /* --digits N for --tf text; 0: the style's default */
    tf_tf_style tf_style; /* --tf-style paper|matlab|latex */
    const char *response; /* --response / --response-peaks LIST */
    tf_eq_style eq_style; /* --equations[=text|latex] */
    const char *sweep;    /* --sweep NAME=FROM:TO:N[:log] */
    const char *plot_dir; /* --plot DIR (--response, --sweep, --signal, --psd, --step) */
    /* Signals and their evaluation (signal.c). */
    int quantity_set;        /* --quantity given */
    const char *signal_path; /* --signal FILE */
    const char *psd_path;    /* --psd FILE */
    tf_weighting weighting;  /* --weighting W; TF_WEIGHT_NONE when not given */
    int weighting_set;       /* --weighting given (none included) */
    tf_weighting curve;      /* --weighting-curve W */
    int evaluate;            /* --evaluate */
    double exposure_h;       /* --exposure HOURS (default 8) */
    double axis_k;           /* --axis-factor K (default 1) */
    int exposure_set, axis_set;
};

/* What every report works from, built once from the options. */
struct job {
    tf_model *model;
    tf_out *outs; /* the selected outputs */
    size_t p;
    int plain;          /* a force input measured at masses: the model's own state space */
    size_t *out;        /* plain: the output masses */
    const char **names; /* the outputs' column stems (stems) */
    char (*stems)[TF_OUTLEN];
    tf_ss *ss;       /* plain: the state space of the force input and output masses */
    tf_drive *drive; /* otherwise: the input and outputs as a drive (drive.h) */
};

/* options.c: fills o from argv, or returns a usage error (one line in
 * err); *exit_now is set when --help or --version has been answered.
 * o->sets is allocated (free it) whatever the result. */
int cli_parse(int argc, char **argv, struct opts *o, int *exit_now, char *err);

/* The option that chooses report r ("--bode", ...). */
const char *cli_report_name(enum report r);

/* job.c: checks the option values that only make sense together (grid,
 * time span), loads the model with its --set overrides, selects the
 * outputs and builds the state space.  free_job frees what it built. */
int cli_load_job(const struct opts *o, struct job *j, char *err);
void cli_free_job(struct job *j);

/* The grid of the reports that choose an end by themselves (the peak
 * search, the figures): an end not given is 0, automatic. */
tf_grid cli_auto_grid(const struct opts *o);

/* TF_EINPUT (the message after prefix, "--weighting: " or "") when the
 * weighting w is not none and an output is a force: ISO 2631-1 weights
 * accelerations. */
int cli_weighted_outputs(const struct job *j, tf_weighting w, const char *prefix, char *err);

/* The name of output k. */
const char *cli_out_name(const struct job *j, size_t k);

/* run.c: runs the chosen report into fp; returns a status, or -1 for a
 * failed check (--check-paper). */
int cli_run(const struct opts *o, struct job *j, FILE *fp, char *err);

/* driverun.c: the reports of a drive (job->drive): the units note of its
 * tables, the factored and coefficient forms with their self-check, the
 * held body's modes and the time responses. */
void cli_drive_note(const struct job *j, tf_quantity q, char *buf, size_t len);
/* The unit of output k per unit input, for quantity q: a drive's, or a
 * mass's per newton. */
void cli_out_unit(const struct job *j, size_t k, tf_quantity q, char *buf, size_t len);
int cli_drive_zpk(const struct opts *o, const struct job *j, tf_zpk **z, char *err);
int cli_drive_coeffs(const struct opts *o, const struct job *j, const tf_zpk *z, const double *w,
                     size_t nf, double *const *num, double *den, double *maxrel, char *err);
int cli_drive_modes(const struct opts *o, const struct job *j, FILE *fp, char *err);
int cli_drive_time(const struct opts *o, const struct job *j, FILE *fp, char *err);
int cli_drive_peaks(const struct opts *o, const struct job *j, FILE *fp, char *err);

/* figdata.c: --figures, the figures' results computed, then written. */
int cli_run_figures(const struct opts *o, struct job *j, FILE *fp, char *err);

#endif
