/* job.c: from the options to what every report works from: model, outputs, state space. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "tfgen/peaks.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The reports that search peaks or draw figures on a grid with detail. */
static int needs_two_points(enum report r)
{
    return r == R_PEAKS || r == R_PAPER_PEAKS || r == R_FIGURES || r == R_RESPONSE_PEAKS ||
           r == R_SWEEP;
}

/* The frequency grid as given: the library says what is wrong in terms of
 * frequencies, the command line in terms of its options.  An end the peak
 * search and the figures choose by themselves is not checked here. */
static int check_grid(const struct opts *o, char *err)
{
    const tf_grid *g = &o->grid;
    int automatic = o->report == R_PEAKS || o->report == R_PAPER_PEAKS || o->report == R_FIGURES;
    int lo = !automatic || o->fmin_set, hi = !automatic || o->fmax_set;

    if (lo && !(isfinite(g->fmin_hz) && g->fmin_hz > 0.0))
        return tf_status_set(err, TF_EINPUT, "--fmin %g: frequencies must be finite and > 0",
                             g->fmin_hz);
    if (hi && !(isfinite(g->fmax_hz) && g->fmax_hz > 0.0))
        return tf_status_set(err, TF_EINPUT, "--fmax %g: frequencies must be finite and > 0",
                             g->fmax_hz);
    if (lo && hi && g->fmax_hz < g->fmin_hz)
        return tf_status_set(err, TF_EINPUT, "--fmax %g Hz is below --fmin %g Hz", g->fmax_hz,
                             g->fmin_hz);
    if (g->points == 0 || g->points > TF_MAX_POINTS)
        return tf_status_set(err, TF_EINPUT, "--points must be 1 to %u, got %zu",
                             (unsigned)TF_MAX_POINTS, g->points);
    if (g->points < 2 && needs_two_points(o->report))
        return tf_status_set(err, TF_EINPUT,
                             "--points %zu: a peak search or a figure needs at least 2 frequencies",
                             g->points);
    return TF_OK;
}

/* The time span of --impulse, --sine and --figures: the simple cases in
 * the options' words, the rest (a whole multiple, the sample limit) as the
 * library words it, after the options' names. */
static int check_time(const struct opts *o, char *err)
{
    char inner[TF_ERRLEN];
    size_t n;
    int rc;

    if (o->report != R_IMPULSE && o->report != R_SINE && o->report != R_FIGURES &&
        o->report != R_STEP)
        return TF_OK;
    if (!(o->dt > 0.0))
        return tf_status_set(err, TF_EINPUT, "--dt: expected a time step > 0, got %g", o->dt);
    if (!(o->tmax > 0.0))
        return tf_status_set(err, TF_EINPUT, "--tmax: expected a time > 0, got %g", o->tmax);
    if ((rc = tf_timeresp_samples(o->tmax, o->dt, &n, inner)) != TF_OK)
        return tf_status_set(err, rc, "--tmax/--dt: %s", inner);
    return TF_OK;
}

/* The values of options that only make sense together. */
static int check_values(const struct opts *o, char *err)
{
    int rc;

    if (o->report == R_POLES || o->report == R_ZEROS || o->report == R_ZPK ||
        o->report == R_CHECK_PAPER || o->report == R_MODES || o->report == R_EQUATIONS ||
        o->report == R_IMPULSE || o->report == R_SINE || o->report == R_STEP ||
        o->report == R_SIGNAL)
        rc = TF_OK;
    else
        rc = check_grid(o, err);
    return rc == TF_OK ? check_time(o, err) : rc;
}

/* The model's output line.  Under an --input motion the line was written for
 * another input: what the motion makes the input itself (the driven mass:
 * --input motion:seat on a model whose line names seat) is left out with a
 * note, and the reaction is the output when nothing is left.  A model whose
 * own motion line drives an output mass is refused by the drive. */
static int default_outputs(const struct opts *opt, const tf_model *m, struct job *j)
{
    size_t k;

    for (k = 0; k < m->n_output; k++) {
        const tf_out *o = &m->output[k];
        int own = opt->input != NULL && m->input == TF_INPUT_MOTION && m->force != TF_GROUND &&
                  o->a == m->force &&
                  (o->kind == TF_OUT_MASS || (o->kind == TF_OUT_REL && o->b == TF_GROUND));

        if (own) {
            fprintf(stderr,
                    "tfgen: note: output '%s' of the model's output line is the input's own "
                    "motion: left out\n",
                    m->mass[o->a].name);
            continue;
        }
        j->outs[j->p++] = *o;
    }
    if (j->p == 0) {
        j->outs[0].kind = TF_OUT_REACTION;
        j->outs[0].a = j->outs[0].b = 0;
        j->p = 1;
    }
    return TF_OK;
}

/* The --output list (comma-separated) or the model's output line, as
 * outputs; a name listed twice is refused. */
static int parse_outputs(const struct opts *o, struct job *j, char *err)
{
    const tf_model *m = j->model;
    size_t cap = o->outputs ? 1 + strlen(o->outputs) / 2 : m->n_output + 1, k;
    const char *s = o->outputs;

    j->outs = calloc(cap ? cap : 1, sizeof *j->outs);
    if (j->outs == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    if (s == NULL)
        return default_outputs(o, m, j);
    for (;;) {
        const char *e = strchr(s, ',');
        size_t len = e ? (size_t)(e - s) : strlen(s);
        char name[TF_OUTLEN], inner[TF_ERRLEN];
        tf_out out;
        int rc;

        if (len == 0 || len >= TF_OUTLEN)
            return tf_status_set(err, TF_EINPUT, "--output: bad list '%s'", o->outputs);
        memcpy(name, s, len);
        name[len] = '\0';
        if ((rc = tf_model_parse_output(m, name, &out, inner)) != TF_OK)
            return tf_status_set(err, rc, "--output: %s", inner);
        for (k = 0; k < j->p; k++)
            if (memcmp(&j->outs[k], &out, sizeof out) == 0)
                return tf_status_set(err, TF_EINPUT, "--output: '%s' listed twice", name);
        j->outs[j->p++] = out;
        if (e == NULL)
            return TF_OK;
        s = e + 1;
    }
}

/* A force input measured at masses: the reports' first form, on the
 * model's own state space. */
static int plain_job(const struct job *j)
{
    size_t k;

    if (j->model->input != TF_INPUT_FORCE)
        return 0;
    for (k = 0; k < j->p; k++)
        if (j->outs[k].kind != TF_OUT_MASS)
            return 0;
    return 1;
}

/* Where the outputs were asked for, for a message about one of them:
 * --output, or the model's output line. */
static void outputs_where(const struct opts *o, const tf_model *m, char *where, size_t len)
{
    if (o->outputs)
        snprintf(where, len, "--output");
    else
        snprintf(where, len, "%s:%u", m->source, m->output_line);
}

/* A drive of the job's outputs (dense state spaces unless sparse).  The
 * drive refuses an output that cannot be a response (TF_EINPUT, the
 * message beginning "output 'NAME'", drive.h): where says where it was
 * asked for. */
static int build_drive(struct job *j, const char *where, int sparse, char *err)
{
    char inner[TF_ERRLEN];
    int rc = sparse ? tf_drive_build_sparse(j->model, j->outs, j->p, &j->drive, err)
                    : tf_drive_build(j->model, j->outs, j->p, &j->drive, err);

    if (rc != TF_EINPUT || strncmp(err, "output '", 8) != 0)
        return rc;
    memcpy(inner, err, sizeof inner);
    return tf_status_set(err, rc, "%s: %s", where, inner);
}

/* Selects the outputs; for a plain job their masses, refusing those that
 * no link path joins to the force mass (the drive checks the others). */
static int select_outputs(const struct opts *o, struct job *j, char *err)
{
    const tf_model *m = j->model;
    unsigned char *reach;
    size_t i;
    int rc;

    if ((rc = parse_outputs(o, j, err)) != TF_OK)
        return rc;
    j->plain = plain_job(j);
    j->out = malloc((j->p ? j->p : 1) * sizeof *j->out);
    reach = malloc(m->n_mass);
    if (reach == NULL || j->out == NULL) {
        free(reach);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    for (i = 0; i < j->p; i++)
        j->out[i] = j->outs[i].a;
    if (j->plain) {
        tf_model_reach(m, m->force, reach);
        for (i = 0; i < j->p; i++) {
            char where[TF_ERRLEN];

            if (reach[j->out[i]])
                continue;
            outputs_where(o, m, where, sizeof where);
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
    unsigned char *reach;
    size_t i, count = 0;

    if (m->input != TF_INPUT_FORCE || (reach = malloc(m->n_mass)) == NULL)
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

/* A failed --set: the library's message names the assignment; the command
 * line adds the option's name where the message does not carry it yet. */
static int set_error(int rc, char *err)
{
    char inner[TF_ERRLEN];

    if (strncmp(err, "--set ", 6) == 0)
        return rc;
    memcpy(inner, err, sizeof inner);
    return tf_status_set(err, rc, "--set %s", inner);
}

static int build_system(const struct opts *o, struct job *j, const char *where, char *err);

/* Appends " with --set A, --set B" to a model's source (tf_model's
 * source[]), cut with "..." where it does not fit. */
static void append_sets(const struct opts *o, char *src)
{
    size_t i, size = sizeof((tf_model *)NULL)->source;

    for (i = 0; i < o->n_sets; i++) {
        size_t used = strlen(src), room = size - used;

        if ((size_t)snprintf(src + used, room, "%s--set %s", i ? ", " : " with ", o->sets[i]) >=
            room)
            strcpy(src + size - 4, "...");
    }
}

int cli_load_job(const struct opts *o, struct job *j, char *err)
{
    char where[TF_ERRLEN];
    size_t i;
    int rc;

    memset(j, 0, sizeof *j);
    if ((rc = check_values(o, err)) != TF_OK)
        return rc;
    rc = o->model_path ? tf_model_read(o->model_path, &j->model, err)
                       : tf_model_builtin(&j->model, err);
    if (rc != TF_OK)
        return rc;
    for (i = 0; i < o->n_sets; i++)
        if ((rc = tf_model_set(j->model, o->sets[i], err)) != TF_OK)
            return set_error(rc, err);
    if (o->input != NULL && (rc = tf_model_set_input(j->model, o->input, err)) != TF_OK) {
        char inner[TF_ERRLEN];

        memcpy(inner, err, sizeof inner);
        return tf_status_set(err, rc, "--%s", inner); /* "--input 'motion:x': ..." */
    }
    if ((rc = select_outputs(o, j, err)) != TF_OK)
        return rc;
    warn_unreached(j->model);
    j->names = malloc((j->p ? j->p : 1) * sizeof *j->names);
    j->stems = malloc((j->p ? j->p : 1) * sizeof *j->stems);
    if (j->names == NULL || j->stems == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i < j->p; i++) {
        tf_model_out_stem(j->model, &j->outs[i], j->stems[i], sizeof j->stems[i]);
        j->names[i] = j->stems[i];
    }
    outputs_where(o, j->model, where, sizeof where);
    rc = build_system(o, j, where, err);
    /* Reports name their model by its source: say what --set changed, now
     * that no message needs the bare file name for FILE:LINE any more (the
     * state space's refusals name a mass's line: "m.model:15: mass 'seat':
     * its links' k/m ... overflows", which " with --set ..." before the
     * line number would garble). */
    append_sets(o, j->model->source);
    if (j->drive != NULL && j->drive->fmodel != NULL)
        append_sets(o, j->drive->fmodel->source);
    if (j->drive != NULL && j->drive->held != NULL)
        append_sets(o, j->drive->held->source);
    return rc;
}

/* The job's state space or drive (or neither, for a sparse Bode). */
static int build_system(const struct opts *o, struct job *j, const char *where, char *err)
{
    /* The response spectra are the sparse solve's at any size, but their
     * integration starts at the poles, the dense eig (18 s at 1000 masses). */
    if (o->report == R_PSD && j->model->n_mass > TF_DENSE_MAX_MASSES)
        return tf_status_set(err, TF_EINPUT,
                             "--psd: model '%s' has %zu masses: the response spectra's integration "
                             "starts at the poles, the eigenvalues of the dense state space, "
                             "limited to %d masses",
                             j->model->source, j->model->n_mass, TF_DENSE_MAX_MASSES);
    /* A model beyond the dense limit has no state space: the Bode table
     * is then the sparse solve's, and every other report refuses it with
     * the dense limit's message. */
    if (o->report == R_BODE && j->model->n_mass > TF_DENSE_MAX_MASSES && j->plain)
        return TF_OK;
    /* A drive's Bode needs no state space either (the held body's sparse
     * solve); its other reports keep the dense limit, where a moving frame
     * counts as one more mass (drive.h). */
    if (o->report == R_BODE && tf_drive_dense_masses(j->model) > TF_DENSE_MAX_MASSES)
        return build_drive(j, where, 1, err);
    /* A step, and weighted peaks, are a drive's reports for every input
     * (driverun.c). */
    if (!j->plain || o->report == R_STEP ||
        ((o->report == R_PEAKS || o->report == R_FIGURES) && o->weighting != TF_WEIGHT_NONE))
        return build_drive(j, where, 0, err);
    return tf_ss_build(j->model, j->out, j->p, &j->ss, err);
}

void cli_free_job(struct job *j)
{
    tf_ss_free(j->ss);
    tf_drive_free(j->drive);
    free(j->names);
    free(j->stems);
    free(j->outs);
    free(j->out);
    tf_model_free(j->model);
}

tf_grid cli_auto_grid(const struct opts *o)
{
    tf_grid g = o->grid;

    g.fmin_hz = o->fmin_set ? g.fmin_hz : 0.0;
    g.fmax_hz = o->fmax_set ? g.fmax_hz : 0.0;
    return g;
}

int cli_weighted_outputs(const struct job *j, tf_weighting w, const char *prefix, char *err)
{
    size_t k;

    for (k = 0; k < j->p && w != TF_WEIGHT_NONE; k++)
        if (tf_model_out_is_force(&j->outs[k]))
            return tf_status_set(err, TF_EINPUT,
                                 "%soutput '%s' is a force: ISO 2631-1 weights accelerations",
                                 prefix, j->names[k]);
    return TF_OK;
}

const char *cli_out_name(const struct job *j, size_t k)
{
    return j->names[k];
}
