/* status.h: status codes and error messages shared by every tfgen module. */
#ifndef TFGEN_STATUS_H
#define TFGEN_STATUS_H

#include <stddef.h>

/*
 * Every library function that can fail returns one of these codes and, on
 * failure, writes a one-line message (no trailing newline) into a caller
 * buffer of TF_ERRLEN bytes.  The library never prints and never exits.
 */
enum tf_status {
    TF_OK = 0,
    TF_EINPUT,   /* bad argument or model content */
    TF_EPARSE,   /* a model or data file that does not parse */
    TF_EIO,      /* a file that cannot be read or written */
    TF_ELAPACK,  /* a LAPACK routine returned info != 0 */
    TF_ENUMERIC, /* a numerically meaningless request (frequency at a pole, ...) */
    TF_ENOMEM,   /* allocation failed */
    TF_ENODATA   /* nothing to draw: a figure writer wrote no file (the message says why) */
};

#define TF_ERRLEN 512

/* Formats a message into err (TF_ERRLEN bytes) like printf and returns code,
 * so that an error path reads `return tf_status_set(err, TF_EINPUT, ...)`.
 * err may be NULL, in which case only the code is returned. */
int tf_status_set(char *err, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Returns a short English name of a status code ("parse error", ...). */
const char *tf_status_name(int code);

#endif
