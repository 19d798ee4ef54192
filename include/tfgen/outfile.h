/* outfile.h: output files written under a temporary name and renamed when complete. */
#ifndef TFGEN_OUTFILE_H
#define TFGEN_OUTFILE_H

#include <stdio.h>

/*
 * An output file is created as PATH.tmpXXXXXX in the same directory and
 * renamed to PATH only by tf_outfile_commit, after every byte reached the
 * file: a failed or interrupted run leaves no file at PATH (or the old one).
 * The commit removes the old file just before the rename (see outfile.c).
 * A PATH that exists and is not a regular file (a device such as /dev/null,
 * a FIFO) is written in place instead, since a rename would replace it.
 */
typedef struct tf_outfile tf_outfile;

/* Opens a temporary file beside path; (*out)->fp is where to write. */
int tf_outfile_open(const char *path, tf_outfile **out, char *err);

/* Standard output as an outfile when it is a regular file (tfgen ... >
 * FILE): written in place, and cut back on tf_outfile_abort to the size it
 * had, so that a failed run leaves it as it found it.  *out is NULL (and
 * the status TF_OK) for anything else, a pipe or a terminal, whose output
 * cannot be taken back. */
int tf_outfile_stdout(tf_outfile **out, char *err);

/* 1 when tf_outfile_abort withdraws everything written (a temporary file or
 * standard output to a regular file); 0 for a device or FIFO written in
 * place, and for NULL. */
int tf_outfile_retractable(const tf_outfile *f);

/* The stream to write to. */
FILE *tf_outfile_stream(tf_outfile *f);

/* Flushes, closes and renames to the final path; on any write error the
 * temporary file is removed and TF_EIO returned.  Frees f. */
int tf_outfile_commit(tf_outfile *f, char *err);

/* Closes and removes the temporary file; frees f.  NULL is a no-op. */
void tf_outfile_abort(tf_outfile *f);

#endif
