/* Internal: file helpers the writers share (io.c). */
#ifndef SHIMMY_IO_INTERNAL_H
#define SHIMMY_IO_INTERNAL_H

#include <stddef.h>
#include <sys/types.h>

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

/* Sync the directory of path (after a rename into it): 0, or the errno of the failure;
 * a file system that cannot sync a directory (EINVAL) counts as done. */
int io_sync_dir(const char *path);

/* fsync fd: 0, or the errno of the failure (EINVAL, ENOTSUP: nothing to sync, done). */
int io_fsync_fd(int fd);

/* Rename tmp onto path and sync path's directory; on failure remove tmp. Either way tmp
 * leaves the registry (io_untrack_temp). SHIMMY_EIO with a message naming path. */
int io_rename_durable(const char *tmp, const char *path, shimmy_error *err);

/* 1 if fd holds a whole PNG: the signature, chunks whose lengths fit, and the IEND chunk
 * (00 00 00 00 IEND AE 42 60 82) ending the file; 0 if cut short or followed by anything. */
int io_png_complete(int fd);

/* ---- io_cleanup.c: the registry that shimmy_cleanup undoes, temporary names ---- */

enum { IO_TEMP_SLOTS = 64, IO_CHILD_SLOTS = 16, IO_DIR_SLOTS = 8, IO_SLOT_PATH = 4352 };

/* The temporary name of path: "path.PID.tmp" (PID ours). 0, or -1 if it does not fit. */
int io_temp_name(const char *path, char *tmp, size_t size);

/* About to write tmp for path: remove what killed runs left beside path (io_remove_stale),
 * then track tmp (shimmy_cleanup removes it). */
void io_temp_claim(const char *path, const char *tmp);

/* io_temp_name, then io_temp_claim: 0, or -1 if the name does not fit. */
int io_temp_begin(const char *path, char *tmp, size_t size);

/* A temporary given up: removed, and out of the registry. */
void io_temp_drop(const char *tmp);

/* The pid in name if it is exactly "base.PID.tmp" (PID decimal, no sign or leading zero),
 * else -1. */
long io_stale_pid(const char *name, const char *base);

/* 1 if no process has this pid (kill(pid, 0) fails with ESRCH); 0 if one has, or unsure. */
int io_pid_dead(long pid);

/* Remove path's siblings "NAME.PID.tmp" (NAME path's file name) whose PID is not alive and
 * not ours: what a killed run left. The number removed. */
int io_remove_stale(const char *path);

/* Remove parent's directories "prefixPID-XXXXXX" (mkdtemp's six characters) that are ours
 * (owner uid) and whose PID is not alive, with what they hold. The number removed. */
int io_remove_dead_dirs(const char *parent, const char *prefix);

/* Remove a directory and what it holds, at most 4 levels deep, by open/getdents64/unlinkat
 * /rmdir only (async-signal-safe). 0, or -1 if it is still there. */
int io_remove_tree(const char *path);

/* The registry of live temporaries, helper programs and private directories (fixed slots,
 * C11 atomics, no lock; async-signal-safe to read). track: 0, or -1 if every slot is taken
 * (or the path does not fit: then shimmy_cleanup does not know of it). untrack: forget it
 * (nothing if unknown). Entries are the registering process's: a fork's copy is ignored. */
int io_track_temp(const char *path);
void io_untrack_temp(const char *path);
int io_track_child(pid_t pid);
void io_untrack_child(pid_t pid);
int io_track_dir(const char *path);
void io_untrack_dir(const char *path);

/* Reap pid, which has ended (seen with waitid's WNOWAIT): it leaves the registry first, so that
 * shimmy_cleanup never kills its pid once another process may have it. 0, or the errno. */
int io_reap_child(pid_t pid, int *status);

/* fork() with every signal blocked across it, the child tracked before any handler runs in
 * the parent. In the child (0 returned): the caller's signal mask back, SIGKILL when the
 * parent dies (Linux), only async-signal-safe calls until exec. -1 with errno on failure. */
pid_t io_fork_tracked(void);

#endif
