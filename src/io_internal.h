/* Internal: file helpers the writers share (io.c). */
#ifndef SHIMMY_IO_INTERNAL_H
#define SHIMMY_IO_INTERNAL_H

#include <stddef.h>

#include "shimmy.h"

/* Write text and a newline to path by a temporary file (shimmy_file_begin/commit); frees
 * text. A NULL text (a failed cJSON_Print) is SHIMMY_ENOMEM. */
int io_write_text(const char *path, char *text, shimmy_error *err);

/* A file installed with the library: $env if set, else rel[0..2] relative to the directory of
 * the object holding anchor (libshimmy.so, or a program linked statically), else install ("":
 * none); access mode (R_OK, X_OK) decides what counts. found gets it (absolute with
 * absolute != 0); NULL if there is none. */
const char *io_companion(const void *anchor, const char *env, const char *const rel[3],
                         const char *install, int mode, int absolute, char *found,
                         size_t size);

#endif
