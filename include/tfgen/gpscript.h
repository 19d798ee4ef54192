/* gpscript.h: what every gnuplot figure writer shares: escaped text, exact numbers, file sets. */
#ifndef TFGEN_GPSCRIPT_H
#define TFGEN_GPSCRIPT_H

#include <stddef.h>
#include <stdio.h>

/* Writes s as the inside of a double-quoted gnuplot string in enhanced
 * text mode: the markup characters ^ _ @ & ~ { } are escaped (a doubled
 * backslash in the string is one backslash to the text), as are " and \. */
void tf_gp_text(FILE *fp, const char *s);

/* Writes v with 17 significant digits (exactly "%.17g"), or NaN, which
 * gnuplot reads as a missing point, when v is not finite. */
void tf_gp_num(FILE *fp, double v);

/* Writes a script's opening: a comment saying what it is, which tfgen
 * option wrote it from which model, how to render it and where the output
 * goes, then the default of the `term` variable (pngcairo). */
void tf_gp_preamble(FILE *fp, const char *base, const char *what, const char *option,
                    const char *source);

/*
 * The files of one figure run, in one directory: each is written to a
 * temporary name and all are renamed together by tf_gpfiles_commit, so a
 * failed run leaves none of them (and removes the directory if it made it).
 */
typedef struct tf_gpfiles tf_gpfiles;

/* Creates dir and its missing parents, as mkdir -p, and an empty file set. */
int tf_gpfiles_alloc(const char *dir, tf_gpfiles **out, char *err);

/* Opens dir/name for writing; *fp stays owned by the set. */
int tf_gpfiles_open(tf_gpfiles *fs, const char *name, FILE **fp, char *err);

/* The number of files opened so far. */
size_t tf_gpfiles_count(const tf_gpfiles *fs);

/* Renames every file to its final name and frees fs; on a write error the
 * files not yet renamed are removed.  Returns TF_OK or TF_EIO. */
int tf_gpfiles_commit(tf_gpfiles *fs, char *err);

/* Removes every file, the directory if tf_gpfiles_alloc made it (and it is
 * empty again, and the parents it made), and frees fs.  NULL is a no-op. */
void tf_gpfiles_abort(tf_gpfiles *fs);

#endif
