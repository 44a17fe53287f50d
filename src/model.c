/* The model of a touchdown: the configuration, checked, and its prepared friction law;
 * read-only once made, shared by any number of simulations. */
#include <stdlib.h>

#include "sim_internal.h"
#include "spot_laws.h"

static int check_run(const shimmy_run *run, shimmy_error *err)
{
    if (!(run->t_end > 0) || !(run->output_step > 0) || !(run->rtol > 0) || !(run->atol > 0) ||
        !(run->V > 0) || !(run->max_step >= 0))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "[run]: need speed > 0, t_end > 0, output_step > 0, rtol > 0, "
                                "atol > 0, max_step >= 0 (got %g, %g, %g, %g, %g, %g)",
                                run->V, run->t_end, run->output_step, run->rtol, run->atol,
                                run->max_step);
    return SHIMMY_OK;
}

/* The law for the aspects of the run's loads, or (any_load) of every load. */
static int prepare_friction(const shimmy_config *cfg, int any_load, shimmy_friction **out,
                            shimmy_error *err)
{
    shimmy_spot spot;
    double lo, hi;
    shimmy_spot_at(&cfg->contact, 0.0, &spot);
    spot_aspect_range(&cfg->contact, any_load, &lo, &hi);
    return shimmy_friction_make(cfg->contact.method, &spot, lo, hi, out, err);
}

int shimmy_simulate_friction(const shimmy_config *cfg, shimmy_friction **out, shimmy_error *err)
{
    return prepare_friction(cfg, 0, out, err);
}

int model_make(const shimmy_config *cfg, const shimmy_friction *friction, int any_load,
               shimmy_model **out, shimmy_error *err)
{
    *out = NULL;
    gear_model g;
    int rc = check_run(&cfg->run, err);
    if (!rc)
        rc = gear_model_init(&g, &cfg->gear, err);
    if (rc)
        return rc;
    if (friction && shimmy_friction_get_method(friction) != cfg->contact.method)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "model: the prepared friction law is '%s', the configuration "
                                "asks '%s'",
                                shimmy_friction_method_name(shimmy_friction_get_method(friction)),
                                shimmy_friction_method_name(cfg->contact.method));
    shimmy_model *m = calloc(1, sizeof *m);
    if (!m)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "model: out of memory");
    m->cfg = *cfg;
    m->gear = g;
    m->landing = cfg->contact.load == SHIMMY_LOAD_LANDING;
    if (m->landing && (rc = landing_model_init(&m->lm, &m->cfg, err)) != 0) {
        free(m);
        return rc;
    }
    m->friction = friction;
    if (!friction) {
        rc = prepare_friction(cfg, any_load, &m->own, err);
        if (rc) {
            free(m);
            return rc;
        }
        m->friction = m->own;
    }
    m->fingerprint = shimmy_config_fingerprint(cfg);
    *out = m;
    return SHIMMY_OK;
}

int shimmy_model_make_with_friction(const shimmy_config *cfg, const shimmy_friction *friction,
                                    shimmy_model **out, shimmy_error *err)
{
    return model_make(cfg, friction, 1, out, err);
}

/* Every load: the normal load may be set as an input. */
int shimmy_model_make(const shimmy_config *cfg, shimmy_model **out, shimmy_error *err)
{
    return model_make(cfg, NULL, 1, out, err);
}

void shimmy_model_delete(shimmy_model *model)
{
    if (!model)
        return;
    shimmy_friction_delete(model->own);
    free(model);
}

const shimmy_config *shimmy_model_config(const shimmy_model *model)
{
    return &model->cfg;
}

