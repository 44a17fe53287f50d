/* Status codes and error messages. */
#include <stdarg.h>
#include <stdio.h>

#include "shimmy.h"

const char *shimmy_status_string(int status)
{
    switch (status) {
    case SHIMMY_OK: return "ok";
    case SHIMMY_EINVAL: return "invalid argument";
    case SHIMMY_ECONFIG: return "configuration error";
    case SHIMMY_EIO: return "input/output error";
    case SHIMMY_ENOMEM: return "out of memory";
    case SHIMMY_ESOLVER: return "time integration failed";
    case SHIMMY_ELAPACK: return "eigenvalue computation failed";
    case SHIMMY_EINTERRUPTED: return "interrupted";
    default: return "unknown status";
    }
}

int shimmy_error_set(shimmy_error *err, int status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = status;
    }
    return status;
}
