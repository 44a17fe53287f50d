/* Saved states of an instance (FMI 2.0 section 2.1.8): the simulation's save (shimmy_sim_save,
 * a replay that restores to the bit) behind a header of the instance's own: the GUID, the
 * state of the state machine, the experiment, the inputs. Serialised, the same bytes. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fmu/fmu_runtime.h"
#include "hash.h"

#define STATE_MAGIC "SHFMU2S1"

typedef struct {
    char magic[8];
    char guid[40];
    uint64_t size;  /* of the whole blob */
    uint64_t check; /* FNV-1a of the whole blob with this field 0: a state changed is refused */
    int32_t state, type;
    double t_start, t_stop;
    int32_t stop_defined, load_from_input;
    double input[4];
} state_head;

/* A state can be taken and set back in every mode (the standard's table); before the
 * initialisation ends the model is made first, and a state set then is kept by it. */
enum { SAVABLE = ST_ANY & ~ST_ERROR, BEFORE_INIT = ST_INSTANTIATED | ST_INIT };

static uint64_t blob_hash(const char *blob, size_t size)
{
    state_head h;
    memcpy(&h, blob, sizeof h);
    h.check = 0;
    uint64_t x = hash_fnv1a64(&h, sizeof h, HASH_FNV64_BASIS);
    return hash_fnv1a64(blob + sizeof h, size - sizeof h, x);
}

static int blob_valid(const fmu_instance *c, const void *blob, size_t size)
{
    state_head h;
    if (!blob || size < sizeof h)
        return 0;
    memcpy(&h, blob, sizeof h);
    return memcmp(h.magic, STATE_MAGIC, 8) == 0 && h.size == size &&
           memcmp(h.guid, c->guid, sizeof h.guid) == 0 && h.type == (int32_t)c->type &&
           h.check == blob_hash(blob, size);
}

FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *out)
{
    fmu_instance *c = fmu_enter(comp, "fmi2GetFMUstate", SAVABLE);
    if (!c)
        return fmi2Error;
    if (!out)
        return fmu_error(c, "fmi2GetFMUstate: a NULL FMUstate pointer");
    if (fmu_ready(c) != fmi2OK)
        return fmi2Error;
    size_t n = shimmy_sim_state_size(c->sim), size = sizeof(state_head) + n;
    /* a state given back is reused, if it is ours and large enough */
    char *blob = *out;
    if (blob && !blob_valid(c, blob, ((state_head *)(void *)blob)->size))
        return fmu_error(c, "fmi2GetFMUstate: *FMUstate is not NULL nor a state of this FMU");
    if (blob && ((state_head *)(void *)blob)->size != size) {
        free(blob);
        blob = NULL;
    }
    if (!blob && !(blob = malloc(size)))
        return fmu_error(c, "fmi2GetFMUstate: out of memory");
    state_head h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, STATE_MAGIC, 8);
    memcpy(h.guid, c->guid, sizeof h.guid);
    h.size = size;
    h.state = c->state;
    h.type = (int32_t)c->type;
    h.t_start = c->t_start;
    h.t_stop = c->t_stop;
    h.stop_defined = c->stop_defined;
    h.load_from_input = c->load_from_input;
    memcpy(h.input, c->input, sizeof h.input);
    memcpy(blob, &h, sizeof h);
    shimmy_error err = {0};
    if (shimmy_sim_save(c->sim, blob + sizeof h, n, NULL, &err) != SHIMMY_OK) {
        free(blob);
        *out = NULL;
        return fmu_fail(c, "fmi2GetFMUstate", &err, 0);
    }
    h.check = blob_hash(blob, size);
    memcpy(blob, &h, sizeof h);
    *out = blob;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state)
{
    fmu_instance *c = fmu_enter(comp, "fmi2SetFMUstate", SAVABLE | ST_ERROR);
    if (!c)
        return fmi2Error;
    const char *blob = state;
    if (!blob || !blob_valid(c, blob, ((const state_head *)(const void *)blob)->size))
        return fmu_error(c, "fmi2SetFMUstate: not a state of this FMU (of its GUID or instantiation token, and kind)");
    state_head h;
    memcpy(&h, blob, sizeof h);
    shimmy_error err = {0};
    if (fmu_ready(c) != fmi2OK)
        return fmi2Error;
    if (shimmy_sim_restore(c->sim, blob + sizeof h, (size_t)h.size - sizeof h, &err) != SHIMMY_OK)
        return fmu_fail(c, "fmi2SetFMUstate", &err, 1);
    c->t_event = shimmy_sim_time(c->sim); /* the importer goes on from the state's time */
    if (c->state & BEFORE_INIT)
        c->restored = 1; /* the initialisation goes on from it */
    else if (!(h.state & BEFORE_INIT))
        c->state = h.state;
    c->t_start = h.t_start;
    c->t_stop = h.t_stop;
    c->stop_defined = h.stop_defined;
    c->load_from_input = h.load_from_input;
    memcpy(c->input, h.input, sizeof h.input);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state)
{
    fmu_instance *c = fmu_enter(comp, "fmi2FreeFMUstate", ST_ANY);
    if (!c)
        return fmi2Error;
    if (!state)
        return fmu_error(c, "fmi2FreeFMUstate: a NULL FMUstate pointer");
    free(*state);
    *state = NULL;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state,
                                                  size_t *size)
{
    fmu_instance *c = fmu_enter(comp, "fmi2SerializedFMUstateSize", ST_ANY);
    if (!c)
        return fmi2Error;
    if (!size || !state || !blob_valid(c, state, ((const state_head *)state)->size))
        return fmu_error(c, "fmi2SerializedFMUstateSize: not a state of this FMU");
    *size = (size_t)((const state_head *)state)->size;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state,
                                             fmi2Byte bytes[], size_t size)
{
    fmu_instance *c = fmu_enter(comp, "fmi2SerializeFMUstate", ST_ANY);
    if (!c)
        return fmi2Error;
    if (!state || !blob_valid(c, state, ((const state_head *)state)->size))
        return fmu_error(c, "fmi2SerializeFMUstate: not a state of this FMU");
    size_t need = (size_t)((const state_head *)state)->size;
    if (!bytes || size < need)
        return fmu_error(c, "fmi2SerializeFMUstate: %zu bytes: expected %zu "
                            "(fmi2SerializedFMUstateSize)",
                         size, need);
    memcpy(bytes, state, need);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[],
                                               size_t size, fmi2FMUstate *state)
{
    fmu_instance *c = fmu_enter(comp, "fmi2DeSerializeFMUstate", ST_ANY);
    if (!c)
        return fmi2Error;
    if (!state || !blob_valid(c, bytes, size))
        return fmu_error(c, "fmi2DeSerializeFMUstate: %zu bytes: not a state serialized by "
                            "this FMU (of the same GUID and kind)",
                         size);
    char *blob = malloc(size);
    if (!blob)
        return fmu_error(c, "fmi2DeSerializeFMUstate: out of memory");
    memcpy(blob, bytes, size);
    *state = blob;
    return fmi2OK;
}
