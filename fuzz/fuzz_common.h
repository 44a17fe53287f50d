/* Helpers shared by the libFuzzer harnesses of fuzz/ (fuzz/README.md). */
#ifndef SHIMMY_FUZZ_COMMON_H
#define SHIMMY_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "shimmy.h"

/* The entry points libFuzzer calls. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

/* Report a broken oracle and abort: libFuzzer saves the input as a crash artifact. */
_Noreturn void fuzz_fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* A failing call must say why: rc a known status, err->status == rc, a non-empty message. */
void fuzz_check_error(const char *what, int rc, const shimmy_error *err);

/* A NUL-terminated copy of n bytes (abort when out of memory). */
char *fuzz_strndup(const uint8_t *data, size_t n);

/* A private directory of this process under $TMPDIR (or /tmp), emptied and removed at exit. */
const char *fuzz_tmpdir(void);

/* dir/name into buf (abort if it does not fit). */
void fuzz_path(char *buf, size_t size, const char *name);

/* Write n bytes to path, replacing it (abort on failure). */
void fuzz_write_file(const char *path, const void *data, size_t n);

/* Remove every file of the private directory (not the directory). */
void fuzz_clean_tmpdir(void);

#endif
