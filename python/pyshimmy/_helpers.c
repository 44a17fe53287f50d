/* pyshimmy's own C, compiled into pyshimmy._lib beside cffi's wrappers. */
#include <signal.h>
#include <string.h>

#include <shimmy.h>

/* Ctrl-C while the library runs without the GIL: Python's handler would only be seen after
 * the call returns, so during long calls this one records the signal and the library's stop
 * and progress callbacks poll it. Only the main thread begins and ends (Python checks). */
static volatile sig_atomic_t pyshimmy_signal;
static struct sigaction pyshimmy_old;
static int pyshimmy_depth;

static void pyshimmy_on_signal(int sig) { pyshimmy_signal = sig; }

/* Catch SIGINT until the matching pyshimmy_interrupt_end; nested calls share one handler. */
int pyshimmy_interrupt_begin(void)
{
    if (pyshimmy_depth++ > 0)
        return 0;
    pyshimmy_signal = 0;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = pyshimmy_on_signal;
    sigemptyset(&sa.sa_mask);
    return sigaction(SIGINT, &sa, &pyshimmy_old);
}

/* Put the previous handler back (outermost call); returns 1 if SIGINT came meanwhile. */
int pyshimmy_interrupt_end(void)
{
    const int got = pyshimmy_signal != 0;
    if (pyshimmy_depth > 0 && --pyshimmy_depth == 0) {
        sigaction(SIGINT, &pyshimmy_old, NULL);
        pyshimmy_signal = 0; /* seen: later calls must not stop on it */
    }
    return got;
}

int pyshimmy_should_stop(void *user)
{
    (void)user;
    return pyshimmy_signal != 0;
}

int pyshimmy_progress_stop(void *user, double t, double t_end)
{
    (void)user, (void)t, (void)t_end;
    return pyshimmy_signal != 0;
}

int pyshimmy_map_progress_stop(void *user, int done, int total)
{
    (void)user, (void)done, (void)total;
    return pyshimmy_signal != 0;
}

/* Samples of shimmy_sim_advance written into rows the caller sized (max of them); with
 * poll, a Ctrl-C caught by pyshimmy_interrupt_begin stops the advance at a sample. */
typedef struct {
    double *rows;
    size_t n, max;
    int status;
    int poll;
} pyshimmy_samples;

int pyshimmy_collect(void *user, shimmy_sim *sim)
{
    pyshimmy_samples *s = user;
    if (s->n >= s->max) {
        s->status = SHIMMY_EINVAL;
        return 1;
    }
    s->status = shimmy_sim_outputs(sim, s->rows + s->n * SHIMMY_NCOL, NULL);
    if (s->status)
        return 1;
    s->n++;
    return s->poll && pyshimmy_signal != 0;
}
