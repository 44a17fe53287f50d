/* Running AUTO-07p: the private directory, the constants file, the program under a time limit,
 * and its output files (fort.7 the branch, fort.8 the solutions, fort.9 the multipliers). */
#define _GNU_SOURCE /* mkdtemp, nftw */
#include <errno.h>
#include <ftw.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include "bifurcation_internal.h"
#include "io_internal.h"

/* shimmy-auto-PID-XXXXXX: a later analysis removes it if this process died without doing so
 * (shimmy_cleanup does on a signal). Kept ones (SHIMMY_AUTO_KEEP) are shimmy-auto-XXXXXX. */
int auto_make_dir(char *path, size_t size, shimmy_error *err)
{
    const char *tmp = getenv("TMPDIR"), *keep = getenv("SHIMMY_AUTO_KEEP");
    int kept = keep && *keep && strcmp(keep, "0") != 0;
    if (!tmp || !*tmp)
        tmp = "/tmp";
    io_remove_dead_dirs(tmp, "shimmy-auto-");
    int n = kept ? snprintf(path, size, "%s/shimmy-auto-XXXXXX", tmp)
                 : snprintf(path, size, "%s/shimmy-auto-%ld-XXXXXX", tmp, (long)getpid());
    if (n < 0 || (size_t)n >= size)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: TMPDIR is too long", tmp);
    if (!mkdtemp(path))
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot make a private directory for AUTO: "
                                "%s", path, strerror(errno));
    if (!kept)
        io_track_dir(path);
    return SHIMMY_OK;
}

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st, (void)flag, (void)ftw;
    remove(path);
    return 0;
}

void auto_remove_dir(const char *path)
{
    if (path && *path) {
        nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
        io_untrack_dir(path);
    }
}

int auto_copy_file(const char *from, const char *to, shimmy_error *err)
{
    FILE *in = fopen(from, "rb"), *out = in ? fopen(to, "wb") : NULL;
    char buf[65536];
    size_t got;
    int rc = SHIMMY_OK;
    if (!in || !out)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: %s", in ? to : from, strerror(errno));
    while (!rc && (got = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, got, out) != got)
            rc = shimmy_error_set(err, SHIMMY_EIO, "%s: %s", to, strerror(errno));
    if (in)
        fclose(in);
    if (out && fclose(out) != 0 && !rc)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: %s", to, strerror(errno));
    return rc;
}

int auto_write_constants(const char *dir, const auto_run *r, const shimmy_bif_options *o,
                         shimmy_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/fort.2", dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: %s", path, strerror(errno));
    double span = fabs(r->rl1 - r->rl0);
    fprintf(f, "NDIM = %d, IPS = %d, IRS = %d, ILP = 1, ISW = %d\nICP = [", r->ndim, r->ips,
            r->irs, r->isw);
    for (int i = 0; i < r->nicp; i++)
        fprintf(f, "%s%d", i ? ", " : "", r->icp[i]);
    /* every point is stored (NPR = 1): its orbit gives the amplitudes */
    fprintf(f, "]\nNTST = %d, NCOL = %d, IAD = %d, ISP = 2, IPLT = 0, NBC = 0, NINT = 0\n"
               "NMX = %d, NPR = 1, MXBF = 0, IID = 2, ITMX = %d, ITNW = %d, NWTN = %d, JAC = 0\n",
            o->ntst, o->ncol, o->iad, o->nmx, o->itmx, o->itnw, o->nwtn);
    fprintf(f, "EPSL = %.17g, EPSU = %.17g, EPSS = %.17g\n", o->epsl, o->epsu, o->epss);
    fprintf(f, "DS = %.17g, DSMIN = %.17g, DSMAX = %.17g, IADS = 1\nNPAR = 12\n",
            r->ds, o->dsmin * span, o->dsmax * span);
    fprintf(f, "RL0 = %.17g, RL1 = %.17g\n", fmin(r->rl0, r->rl1), fmax(r->rl0, r->rl1));
    if (r->along_p1 && o->nat > 0) {
        fprintf(f, "UZR = {1: [");
        for (int i = 0; i < o->nat && i < 8; i++)
            fprintf(f, "%s%.17g", i ? ", " : "", o->at[i]);
        fprintf(f, "]}\n");
    }
    if (!isnan(r->p2_lo))
        fprintf(f, "UZSTOP = {2: [%.17g, %.17g]}\n", r->p2_lo, r->p2_hi);
    else if (!isnan(r->max_period))
        fprintf(f, "UZSTOP = {11: %.17g}\n", r->max_period);
    if (fclose(f) != 0)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: %s", path, strerror(errno));
    return SHIMMY_OK;
}

extern char **environ;

/* The environment of the program: ours with OMP_NUM_THREADS=1 (AUTO's OpenMP threads would
 * call the one field at once). Made before the fork: the child only opens and execs. */
static char **program_environment(void)
{
    size_t n = 0;
    while (environ[n])
        n++;
    char **env = malloc((n + 2) * sizeof *env);
    if (!env)
        return NULL;
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (strncmp(environ[i], "OMP_NUM_THREADS=", 16) != 0)
            env[k++] = environ[i];
    env[k++] = "OMP_NUM_THREADS=1";
    env[k] = NULL;
    return env;
}

/* Start the program in dir with its output into dir/auto.log; -1 if it cannot be started. */
static pid_t start_program(const char *program, const char *dir)
{
    char log[4200];
    snprintf(log, sizeof log, "%s/auto.log", dir);
    char **env = program_environment();
    if (!env)
        return -1;
    char *const argv[] = {(char *)program, NULL};
    pid_t pid = io_fork_tracked(); /* shimmy_cleanup stops it */
    if (pid == 0) {
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (fd < 0 || chdir(dir) != 0)
            _exit(126);
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
        execve(program, argv, env);
        _exit(127);
    }
    free(env);
    return pid;
}

/* Wait for pid up to timeout s; kill it then. *status gets its wait status. */
static int wait_program(pid_t pid, double timeout, int *status)
{
    struct timespec t0, now, nap = {0, 2000000};
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        siginfo_t si;
        si.si_pid = 0;
        int w = waitid(P_PID, (id_t)pid, &si, WEXITED | WNOHANG | WNOWAIT);
        if (w == 0 && si.si_pid == pid)
            return io_reap_child(pid, status) ? -1 : 0;
        if (w < 0 && errno != EINTR) {
            io_untrack_child(pid);
            return -1;
        }
        clock_gettime(CLOCK_MONOTONIC, &now);
        if ((double)(now.tv_sec - t0.tv_sec) + 1e-9 * (double)(now.tv_nsec - t0.tv_nsec) >
            timeout) {
            kill(pid, SIGKILL);
            while (waitid(P_PID, (id_t)pid, &si, WEXITED | WNOWAIT) != 0 && errno == EINTR)
                ;
            io_reap_child(pid, status);
            return 1;
        }
        nanosleep(&nap, NULL);
        if (nap.tv_nsec < 50000000)
            nap.tv_nsec *= 2;
    }
}

/* ---------------------------------------------------------------------------------------- */
/* fort.7: one line per point after a header naming the columns                             */

typedef struct {
    int par1, par2, norm, period;
} columns;

/* Columns are separated by two or more blanks ("MAX U(1)" is one name). */
static void read_header(const char *line, columns *c)
{
    memset(c, -1, sizeof *c);
    const char *p = strstr(line, "LAB");
    if (!p)
        return;
    p += 3;
    for (int col = 0;; col++) {
        while (*p == ' ')
            p++;
        if (!*p || *p == '\n')
            break;
        const char *e = p;
        while (*e && *e != '\n' && !(e[0] == ' ' && e[1] == ' '))
            e++;
        int len = (int)(e - p);
        if (len == 6 && !strncmp(p, "PAR(1)", 6))
            c->par1 = col;
        else if (len == 6 && !strncmp(p, "PAR(2)", 6))
            c->par2 = col;
        else if (len == 7 && !strncmp(p, "L2-NORM", 7))
            c->norm = col;
        else if ((len == 6 && !strncmp(p, "PERIOD", 6)) || (len == 7 && !strncmp(p, "PAR(11)", 7)))
            c->period = col;
        p = e;
    }
}

/* On a curve AUTO writes 10 x (the curve's kind) + the point's type (34: a regular point on
 * a Hopf curve, 32 its fold, -34 a UZ); the codimension-two points keep their own codes. */
static int point_type(int ty)
{
    static const int codim2[] = {-13, -21, -22, -23, -25, -31, -32, -33, -55, -76, -85, -86, -87,
                                 -88, 23, 28, 77, 78, 83, 87, 88};
    if (ty > -10 && ty < 10)
        return ty;
    for (size_t i = 0; i < sizeof codim2 / sizeof *codim2; i++)
        if (ty == codim2[i])
            return ty;
    return ty < 0 ? -(-ty % 10) : ty % 10;
}

static auto_point *push_point(auto_result *res)
{
    if (res->n == res->cap) {
        size_t cap = res->cap ? 2 * res->cap : 64;
        auto_point *p = realloc(res->p, cap * sizeof *p);
        if (!p)
            return NULL;
        res->p = p;
        res->cap = cap;
    }
    auto_point *q = &res->p[res->n++];
    memset(q, 0, sizeof *q);
    q->period = NAN;
    q->par[1] = NAN;
    for (int i = 0; i < SHIMMY_FIELD_MAX; i++)
        q->mult_re[i] = q->mult_im[i] = NAN;
    return q;
}

static int read_fort7(const char *dir, auto_result *res, shimmy_error *err)
{
    char path[4200], line[4096];
    snprintf(path, sizeof path, "%s/fort.7", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return SHIMMY_OK; /* no branch: the caller reports the program's log */
    columns c = {-1, -1, -1, -1};
    int rc = SHIMMY_OK;
    while (!rc && fgets(line, sizeof line, f)) {
        int br, pt, ty, lab, used;
        if (sscanf(line, "%d%n", &br, &used) != 1)
            continue;
        if (br == 0) {
            if (strstr(line, " PT ") && strstr(line, "LAB"))
                read_header(line, &c);
            continue;
        }
        const char *p = line + used;
        if (sscanf(p, "%d %d %d%n", &pt, &ty, &lab, &used) != 3 || c.par1 < 0)
            continue;
        p += used;
        double v[64];
        int nv = 0;
        char *end;
        for (double x = strtod(p, &end); end != p && nv < 64; x = strtod(p, &end)) {
            v[nv++] = x;
            p = end;
        }
        auto_point *q = push_point(res);
        if (!q) {
            rc = shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
            break;
        }
        q->pt = abs(pt);
        q->type = point_type(ty);
        q->label = lab;
        if (c.par1 >= nv || !isfinite(v[c.par1])) { /* AUTO went on with NaN: no convergence */
            q->type = SHIMMY_POINT_MX;
            q->par[0] = res->n > 1 ? res->p[res->n - 2].par[0] : NAN;
            q->par[1] = res->n > 1 ? res->p[res->n - 2].par[1] : NAN;
            q->norm = q->period = NAN;
            break;
        }
        q->label = lab;
        q->stable = pt < 0; /* AUTO marks stable points with a negative number */
        q->par[0] = c.par1 < nv ? v[c.par1] : NAN;
        q->par[1] = c.par2 >= 0 && c.par2 < nv ? v[c.par2] : NAN;
        q->norm = c.norm >= 0 && c.norm < nv ? v[c.norm] : NAN;
        q->period = c.period >= 0 && c.period < nv ? v[c.period] : NAN;
    }
    fclose(f);
    return rc;
}

/* ---------------------------------------------------------------------------------------- */
/* fort.8: per stored point a header, then NROWPR lines: the mesh (t, u), ..., PAR           */

static auto_point *find_point(auto_result *res, int pt)
{
    for (size_t i = res->n; i-- > 0;)
        if (res->p[i].pt == pt)
            return &res->p[i];
    return NULL;
}

/* The numbers of the next `rows` lines of f into *v (grown as needed); their count. */
static long read_numbers(FILE *f, long rows, double **v, long *cap)
{
    char line[4096];
    long n = 0;
    for (long r = 0; r < rows && fgets(line, sizeof line, f); r++) {
        char *p = line, *end;
        for (double x = strtod(p, &end); end != p; x = strtod(p, &end)) {
            if (n == *cap) {
                long c = *cap ? 2 * *cap : 4096;
                double *nv = realloc(*v, (size_t)c * sizeof **v);
                if (!nv)
                    return -1;
                *v = nv;
                *cap = c;
            }
            (*v)[n++] = x;
            p = end;
        }
    }
    return n;
}

static void take_solution(auto_point *q, const double *v, long nv, const long *h, int ndim)
{
    long ntpl = h[6], nar = h[7], ntst = h[9], ncol = h[10], npar = h[11];
    if (q->type == SHIMMY_POINT_MX || nar < ndim + 1 || ntpl * nar > nv || npar > nv)
        return;
    q->has_solution = 1;
    if (ntpl == 1) { /* an equilibrium; a curve's point stores more after u */
        for (int i = 0; i < ndim; i++)
            q->u[i] = q->mean[i] = v[1 + i];
    } else if (nar == ndim + 1) {
        orbit_measure(v, (int)ntpl, ndim, (int)ntst, (int)ncol, q->mean, q->amplitude);
        for (int i = 0; i < ndim; i++)
            q->u[i] = v[1 + i];
    }
    const double *par = v + nv - npar;
    if (npar >= 11 && ntpl > 1)
        q->period = par[10];
}

static int read_fort8(const char *dir, int ndim, auto_result *res, shimmy_error *err)
{
    char path[4200], line[4096];
    snprintf(path, sizeof path, "%s/fort.8", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return SHIMMY_OK;
    double *v = NULL;
    long cap = 0;
    int rc = SHIMMY_OK;
    while (fgets(line, sizeof line, f)) {
        long h[16];
        int k = 0;
        char *p = line, *end;
        for (long x = strtol(p, &end, 10); end != p && k < 16; x = strtol(p, &end, 10)) {
            h[k++] = x;
            p = end;
        }
        if (k < 12)
            continue;
        long nv = read_numbers(f, h[8], &v, &cap);
        if (nv < 0) {
            rc = shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
            break;
        }
        auto_point *q = find_point(res, (int)labs(h[1]));
        if (q)
            take_solution(q, v, nv, h, ndim);
    }
    free(v);
    fclose(f);
    return rc;
}

/* fort.9: "BR PT Multiplier k re im Abs. Val. |m|" for each point of a cycle branch. */
static void read_fort9(const char *dir, auto_result *res)
{
    char path[4200], line[4096];
    snprintf(path, sizeof path, "%s/fort.9", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return;
    while (fgets(line, sizeof line, f)) {
        int br, pt, k;
        double re, im;
        if (sscanf(line, "%d %d Multiplier %d %lf %lf", &br, &pt, &k, &re, &im) != 5)
            continue;
        auto_point *q = find_point(res, abs(pt));
        if (q && k >= 1 && k <= SHIMMY_FIELD_MAX) {
            q->mult_re[k - 1] = re;
            q->mult_im[k - 1] = im;
        }
    }
    fclose(f);
}

static void read_log_tail(const char *dir, auto_result *res)
{
    char path[4200], line[512];
    snprintf(path, sizeof path, "%s/auto.log", dir);
    FILE *f = fopen(path, "r");
    res->log_tail[0] = 0;
    if (!f)
        return;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = 0;
        /* gfortran's note on IEEE flags is no message of ours or AUTO's */
        if (*line && !strstr(line, "floating-point exceptions") && !strstr(line, "Total Time"))
            snprintf(res->log_tail, sizeof res->log_tail, "%.199s", line);
    }
    fclose(f);
}

int auto_execute(const char *program, const char *dir, int ndim, double timeout,
                 auto_result *res, shimmy_error *err)
{
    memset(res, 0, sizeof *res);
    pid_t pid = start_program(program, dir);
    if (pid < 0)
        return shimmy_error_set(err, SHIMMY_EIO, "cannot start %s: %s", program, strerror(errno));
    int status = 0, waited = wait_program(pid, timeout, &status);
    if (waited < 0)
        return shimmy_error_set(err, SHIMMY_EIO, "waiting for %s: %s", program, strerror(errno));
    read_log_tail(dir, res);
    if (waited == 1)
        return shimmy_error_set(err, SHIMMY_EINTERRUPTED, "AUTO ran past its time limit of "
                                "%g s and was stopped", timeout);
    res->exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (res->exit_status == 126 || res->exit_status == 127)
        return shimmy_error_set(err, SHIMMY_EIO, "cannot run %s in %s (exit status %d)", program,
                                dir, res->exit_status);
    int rc = read_fort7(dir, res, err);
    if (!rc)
        rc = read_fort8(dir, ndim, res, err);
    if (!rc)
        read_fort9(dir, res);
    return rc;
}

void auto_result_free(auto_result *res)
{
    free(res->p);
    memset(res, 0, sizeof *res);
}
