/* What a run leaves if it is stopped: the registry of the library's live temporary files,
 * helper programs (gnuplot, AUTO) and private directories, in fixed slots with C11 atomics
 * (no lock), which shimmy_cleanup undoes from a signal handler; the temporary names
 * (FINAL.PID.tmp, AUTO's shimmy-auto-PID-XXXXXX) by which a later run recognises and removes
 * what a killed one left. */
#define _GNU_SOURCE /* syscall, O_DIRECTORY, O_NOFOLLOW */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "io_internal.h"

/* A slot's state: its phase in the low two bits, a generation above them (bumped whenever
 * the slot is freed, so that a stale compare-and-swap never frees the slot's next owner). */
enum { FREE = 0, FILLING = 1, LIVE = 2, CLEANING = 3, PHASE = 3, NEXT = 4 };

typedef struct {
    _Atomic unsigned state;
    pid_t owner; /* the registering process; written before LIVE is published */
    char path[IO_SLOT_PATH];
} path_slot;

typedef struct {
    _Atomic long pid; /* 0 free, -1 being filled */
    pid_t owner;
} child_slot;

static path_slot temps[IO_TEMP_SLOTS], dirs[IO_DIR_SLOTS];
static child_slot children[IO_CHILD_SLOTS];

static int track(path_slot *s, int n, const char *path)
{
    size_t len = strlen(path);
    if (len >= sizeof s->path)
        return -1;
    for (int i = 0; i < n; i++) {
        unsigned st = atomic_load(&s[i].state);
        if ((st & PHASE) != FREE ||
            !atomic_compare_exchange_strong(&s[i].state, &st, (st & ~PHASE) | FILLING))
            continue;
        memcpy(s[i].path, path, len + 1);
        s[i].owner = getpid();
        atomic_store(&s[i].state, (st & ~PHASE) | LIVE);
        return 0;
    }
    return -1;
}

static void untrack(path_slot *s, int n, const char *path)
{
    pid_t self = getpid();
    for (int i = 0; i < n; i++) {
        unsigned st = atomic_load(&s[i].state);
        if ((st & PHASE) == LIVE && s[i].owner == self && strcmp(s[i].path, path) == 0 &&
            atomic_compare_exchange_strong(&s[i].state, &st, (st & ~PHASE) + NEXT))
            return;
    }
}

/* Undo every live entry of this process: unlink the file, or remove the directory. */
static void undo(path_slot *s, int n, int directory)
{
    pid_t self = getpid();
    for (int i = 0; i < n; i++) {
        unsigned st = atomic_load(&s[i].state);
        if ((st & PHASE) != LIVE || s[i].owner != self ||
            !atomic_compare_exchange_strong(&s[i].state, &st, (st & ~PHASE) | CLEANING))
            continue;
        if (directory)
            io_remove_tree(s[i].path);
        else
            unlink(s[i].path);
        atomic_store(&s[i].state, (st & ~PHASE) + NEXT);
    }
}

int io_track_temp(const char *path) { return track(temps, IO_TEMP_SLOTS, path); }
void io_untrack_temp(const char *path) { untrack(temps, IO_TEMP_SLOTS, path); }
int io_track_dir(const char *path) { return track(dirs, IO_DIR_SLOTS, path); }
void io_untrack_dir(const char *path) { untrack(dirs, IO_DIR_SLOTS, path); }

int io_track_child(pid_t pid)
{
    for (int i = 0; i < IO_CHILD_SLOTS && pid > 0; i++) {
        long expected = 0;
        if (!atomic_compare_exchange_strong(&children[i].pid, &expected, -1))
            continue;
        children[i].owner = getpid();
        atomic_store(&children[i].pid, (long)pid);
        return 0;
    }
    return -1;
}

void io_untrack_child(pid_t pid)
{
    for (int i = 0; i < IO_CHILD_SLOTS && pid > 0; i++) {
        long expected = pid;
        if (children[i].owner == getpid() &&
            atomic_compare_exchange_strong(&children[i].pid, &expected, 0))
            return;
    }
}

void shimmy_cleanup(void)
{
    int saved = errno;
    pid_t self = getpid();
    /* the children first: a gnuplot still running would write its file again */
    for (int i = 0; i < IO_CHILD_SLOTS; i++) {
        long pid = atomic_load(&children[i].pid);
        if (pid <= 0 || children[i].owner != self ||
            !atomic_compare_exchange_strong(&children[i].pid, &pid, 0))
            continue;
        kill((pid_t)pid, SIGKILL);
        while (waitpid((pid_t)pid, NULL, 0) < 0 && errno == EINTR)
            ;
    }
    undo(temps, IO_TEMP_SLOTS, 0);
    undo(dirs, IO_DIR_SLOTS, 1);
    errno = saved;
}

int io_reap_child(pid_t pid, int *status)
{
    io_untrack_child(pid);
    while (waitpid(pid, status, 0) < 0)
        if (errno != EINTR)
            return errno;
    return 0;
}

pid_t io_fork_tracked(void)
{
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    pid_t parent = getpid(), pid = fork();
    if (pid == 0) {
#ifdef __linux__
        prctl(PR_SET_PDEATHSIG, SIGKILL); /* a killed run does not leave it running */
        if (getppid() != parent)
            _exit(127);
#endif
        sigprocmask(SIG_SETMASK, &old, NULL);
        return 0;
    }
    int e = errno;
    if (pid > 0)
        io_track_child(pid);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    errno = e;
    return pid;
}

/* ---- signals ---- */

static _Atomic long handler_owner; /* the process that installed the handlers */

static void on_signal(int sig)
{
    if (getpid() == (pid_t)atomic_load(&handler_owner))
        shimmy_cleanup();
    /* then die of the signal: the default action, delivered once the handler unblocks it */
    struct sigaction dfl;
    memset(&dfl, 0, sizeof dfl);
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(sig, &dfl, NULL);
    raise(sig);
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, sig);
    pthread_sigmask(SIG_UNBLOCK, &s, NULL);
}

int shimmy_cleanup_on_signals(shimmy_error *err)
{
    static const int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < 3; i++)
        sigaddset(&sa.sa_mask, sigs[i]); /* one cleanup at a time */
    atomic_store(&handler_owner, (long)getpid());
    for (int i = 0; i < 3; i++) {
        if (sigaction(sigs[i], NULL, &old) != 0)
            return shimmy_error_set(err, SHIMMY_EIO, "signal %d: %s", sigs[i], strerror(errno));
        if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN)
            continue; /* ignored when we started (nohup, a background job): stays ignored */
        if (sigaction(sigs[i], &sa, NULL) != 0)
            return shimmy_error_set(err, SHIMMY_EIO, "signal %d: %s", sigs[i], strerror(errno));
    }
    return SHIMMY_OK;
}

/* ---- removing directories without the C library's allocations ---- */

struct dirent64_record { /* what getdents64 writes */
    unsigned long long d_ino;
    long long d_off;
    unsigned short d_reclen;
    unsigned char d_type;
    char d_name[];
};

/* Remove dirfd/name and what it holds, depth levels of directories below it at most. */
static int remove_tree_at(int dirfd, const char *name, int depth)
{
    int fd = openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0)
        return unlinkat(dirfd, name, 0) == 0 || errno == ENOENT ? 0 : -1;
    _Alignas(8) char buf[4096];
    for (int pass = 0; pass < 3; pass++) { /* again if a pass raced with new entries */
        lseek(fd, 0, SEEK_SET);
        long n;
        while ((n = syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0) {
            for (long off = 0; off < n;) {
                struct dirent64_record *e = (struct dirent64_record *)(void *)(buf + off);
                off += e->d_reclen;
                const char *s = e->d_name;
                if (s[0] == '.' && (s[1] == 0 || (s[1] == '.' && s[2] == 0)))
                    continue;
                if (unlinkat(fd, s, 0) != 0 && (errno == EISDIR || errno == EPERM) && depth > 0)
                    remove_tree_at(fd, s, depth - 1);
            }
        }
        if (unlinkat(dirfd, name, AT_REMOVEDIR) == 0 || errno == ENOENT) {
            close(fd);
            return 0;
        }
        if (errno != ENOTEMPTY && errno != EEXIST)
            break;
    }
    close(fd);
    return -1;
}

int io_remove_tree(const char *path) { return remove_tree_at(AT_FDCWD, path, 3); }

/* ---- temporary names, and what dead runs left ---- */

int io_temp_name(const char *path, char *tmp, size_t size)
{
    int n = snprintf(tmp, size, "%s.%ld.tmp", path, (long)getpid());
    return n < 0 || (size_t)n >= size ? -1 : 0;
}

void io_temp_claim(const char *path, const char *tmp)
{
    io_remove_stale(path);
    io_track_temp(tmp);
}

int io_temp_begin(const char *path, char *tmp, size_t size)
{
    if (io_temp_name(path, tmp, size))
        return -1;
    io_temp_claim(path, tmp);
    return 0;
}

void io_temp_drop(const char *tmp)
{
    remove(tmp);
    io_untrack_temp(tmp);
}

/* s[0..n-1] as a pid printed by %ld (digits, no leading zero), or -1. */
static long parse_pid(const char *s, size_t n)
{
    long v = 0;
    if (n == 0 || n > 9 || s[0] == '0')
        return -1;
    for (size_t i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9')
            return -1;
        v = 10 * v + (s[i] - '0');
    }
    return v;
}

long io_stale_pid(const char *name, const char *base)
{
    size_t nb = strlen(base), nn = strlen(name);
    if (nb == 0 || nn < nb + 6 || strncmp(name, base, nb) != 0 || name[nb] != '.' ||
        strcmp(name + nn - 4, ".tmp") != 0)
        return -1;
    return parse_pid(name + nb + 1, nn - nb - 5);
}

int io_pid_dead(long pid)
{
    if (pid <= 0 || pid > INT_MAX)
        return 0;
    return kill((pid_t)pid, 0) == -1 && errno == ESRCH;
}

/* path's directory into dir ("." for a bare name); its file name, or NULL. */
static const char *split(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/'), *base = slash ? slash + 1 : path;
    size_t n = !slash ? 1 : slash == path ? 1 : (size_t)(slash - path);
    if (n + 1 > size || !*base)
        return NULL;
    memcpy(dir, !slash ? "." : slash == path ? "/" : path, n);
    dir[n] = 0;
    return base;
}

int io_remove_stale(const char *path)
{
    char dir[IO_SLOT_PATH];
    const char *base = split(path, dir, sizeof dir);
    DIR *d = base ? opendir(dir) : NULL;
    if (!d)
        return 0;
    int removed = 0, saved = errno;
    long self = (long)getpid();
    for (struct dirent *e; (e = readdir(d));) {
        long pid = io_stale_pid(e->d_name, base);
        if (pid > 0 && pid != self && io_pid_dead(pid) && unlinkat(dirfd(d), e->d_name, 0) == 0)
            removed++;
    }
    closedir(d);
    errno = saved;
    return removed;
}

/* The pid of name if it is "prefixPID-XXXXXX", else -1. */
static long dir_pid(const char *name, const char *prefix)
{
    size_t np = strlen(prefix), nn = strlen(name);
    if (nn < np + 8 || strncmp(name, prefix, np) != 0 || name[nn - 7] != '-')
        return -1;
    for (size_t i = nn - 6; i < nn; i++)
        if (!((name[i] >= 'a' && name[i] <= 'z') || (name[i] >= 'A' && name[i] <= 'Z') ||
              (name[i] >= '0' && name[i] <= '9')))
            return -1;
    return parse_pid(name + np, nn - 7 - np);
}

int io_remove_dead_dirs(const char *parent, const char *prefix)
{
    DIR *d = opendir(parent);
    if (!d)
        return 0;
    int removed = 0, saved = errno;
    long self = (long)getpid();
    for (struct dirent *e; (e = readdir(d));) {
        long pid = dir_pid(e->d_name, prefix);
        struct stat st;
        if (pid > 0 && pid != self && fstatat(dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 &&
            S_ISDIR(st.st_mode) && st.st_uid == geteuid() && io_pid_dead(pid) &&
            remove_tree_at(dirfd(d), e->d_name, 3) == 0)
            removed++;
    }
    closedir(d);
    errno = saved;
    return removed;
}
