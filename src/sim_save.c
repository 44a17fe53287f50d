/* Save and restore of a simulation (simulation.c's file comment says why it is a replay). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sim_internal.h"

#define SAVE_MAGIC "SHIMMYS1"
#define SAVE_VERSION 4 /* 3: the driven attachment, samples and events; 4: stick and slip */

typedef struct {
    char magic[8];
    uint32_t version, pad;
    uint64_t fingerprint;
    uint64_t nops;
    sim_point base, now;
} save_head;

/* A simulation whose inputs or state changed since its integrator started saves as a base of
 * its own (it restarts there anyway). */
static size_t saved_ops(const shimmy_sim *sim)
{
    return sim->stale ? 0 : sim->nops;
}

size_t shimmy_sim_state_size(const shimmy_sim *sim)
{
    return sizeof(save_head) + saved_ops(sim) * sizeof(sim_op);
}

int shimmy_sim_save(const shimmy_sim *sim, void *buf, size_t size, size_t *written,
                    shimmy_error *err)
{
    size_t need = shimmy_sim_state_size(sim);
    if (written)
        *written = 0;
    if (sim->failed)
        return refuse_failed(sim, err);
    if (!buf || size < need)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "save: buffer of %zu bytes: expected at least %zu "
                                "(shimmy_sim_state_size)",
                                size, need);
    save_head h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, SAVE_MAGIC, 8);
    h.version = SAVE_VERSION;
    h.fingerprint = sim->model->fingerprint;
    h.nops = saved_ops(sim);
    h.base = sim->base;
    h.now = sim->now;
    h.now.n_friction = sim->sd.n_friction;
    h.now.n_jac = sim->sd.n_jac;
    if (sim->stale)
        h.base = h.now;
    memcpy(buf, &h, sizeof h);
    if (h.nops)
        memcpy((char *)buf + sizeof h, sim->ops, sim->nops * sizeof *sim->ops);
    if (written)
        *written = need;
    return SHIMMY_OK;
}

/* Replay the saved calls from the base; the state reached must be the saved one. */
static int replay(shimmy_sim *sim, const sim_op *ops, size_t nops, shimmy_error *err)
{
    for (size_t i = 0; i < nops; i++) {
        int rc = log_op(sim, ops[i].kind, ops[i].t_stop, ops[i].step, (long)ops[i].ncalls, err);
        long ncalls = 0;
        if (!rc && ops[i].kind == OP_ADVANCE)
            rc = advance_calls(sim, ops[i].t_stop, ops[i].step, NULL, (long)ops[i].ncalls,
                               &ncalls, err);
        else if (!rc && ops[i].kind == OP_STEP)
            rc = step_call(sim, ops[i].t_stop, err);
        else if (!rc && ops[i].kind == OP_SAMPLE)
            rc = sample_calls(sim, ops[i].step, ops[i].t_stop, &ncalls, err);
        else if (!rc)
            rc = shimmy_error_set(err, SHIMMY_EINVAL, "restore: saved call %zu of kind %d: "
                                  "expected a state saved by shimmy_sim_save", i, ops[i].kind);
        if (rc)
            return rc;
    }
    return SHIMMY_OK;
}

int shimmy_sim_restore(shimmy_sim *sim, const void *buf, size_t size, shimmy_error *err)
{
    save_head h;
    if (!buf || size < sizeof h)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "restore: %zu bytes: expected a state saved by shimmy_sim_save",
                                size);
    memcpy(&h, buf, sizeof h);
    if (memcmp(h.magic, SAVE_MAGIC, 8) != 0 || h.version != SAVE_VERSION ||
        h.nops > (size - sizeof h) / sizeof(sim_op) || size != sizeof h + h.nops * sizeof(sim_op))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "restore: not a state saved by shimmy_sim_save of this version "
                                "(%zu bytes)",
                                size);
    if (h.fingerprint != sim->model->fingerprint)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "restore: the state was saved from a simulation of another "
                                "configuration: expected one of the same model");
    sim_op *ops = NULL;
    if (h.nops) {
        ops = malloc(h.nops * sizeof *ops);
        if (!ops)
            return shimmy_error_set(err, SHIMMY_ENOMEM, "restore: out of memory");
        memcpy(ops, (const char *)buf + sizeof h, h.nops * sizeof *ops);
    }
    integrator_free(sim);
    sim->now = h.base;
    sim->sd.n_friction = (long)h.base.n_friction;
    sim->sd.n_jac = (long)h.base.n_jac;
    int rc = integrator_start(sim, err); /* no integrator left: the base counters stay */
    if (!rc)
        rc = replay(sim, ops, (size_t)h.nops, err);
    free(ops);
    if (!rc && (sim->now.t != h.now.t || memcmp(sim->now.s, h.now.s, sizeof h.now.s) != 0 ||
                sim->sd.n_friction != (long)h.now.n_friction))
        rc = shimmy_error_set(err, SHIMMY_ESOLVER,
                              "restore: the replay reached t = %.17g s, not the saved %.17g s",
                              sim->now.t, h.now.t);
    if (rc) {
        sim->failed = 1;
        return rc;
    }
    sim->now.n_out = h.now.n_out;
    return SHIMMY_OK;
}
