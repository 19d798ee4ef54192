/* status.c: formatting of error messages into caller buffers. */
#include "tfgen/status.h"

#include <stdarg.h>
#include <stdio.h>

int tf_status_set(char *err, int code, const char *fmt, ...)
{
    va_list ap;

    if (err == NULL)
        return code;
    va_start(ap, fmt);
    vsnprintf(err, TF_ERRLEN, fmt, ap);
    va_end(ap);
    return code;
}

const char *tf_status_name(int code)
{
    switch (code) {
    case TF_OK:
        return "ok";
    case TF_EINPUT:
        return "bad input";
    case TF_EPARSE:
        return "parse error";
    case TF_EIO:
        return "i/o error";
    case TF_ELAPACK:
        return "LAPACK failure";
    case TF_ENUMERIC:
        return "numerical trouble";
    case TF_ENOMEM:
        return "out of memory";
    case TF_ENODATA:
        return "nothing to draw";
    default:
        return "unknown error";
    }
}
