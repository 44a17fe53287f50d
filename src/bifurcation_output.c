/* Files and figures of a bifurcation analysis (docs/bifurcation.md): every file under a
 * temporary name, renamed when complete; gnuplot draws into a temporary PNG. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "io_internal.h"
#include "shimmy.h"

static int join(char *buf, size_t size, const char *dir, const char *name, shimmy_error *err)
{
    int n = snprintf(buf, size, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= size)
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s/%s: path too long", dir, name);
    return SHIMMY_OK;
}

static void put(FILE *f, double v)
{
    fputc(',', f);
    shimmy_fprint_double(f, v);
}

static int write_csv(const char *path, const shimmy_bifurcation *r, shimmy_error *err)
{
    char tmp[4200];
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err->status;
    fprintf(f, "branch,kind,type,stable,%s,%s,period,norm", r->param[0],
            r->param[1][0] ? r->param[1] : "p2");
    for (int i = 0; i < r->n; i++)
        fprintf(f, ",%s", r->state_names[i]);
    for (int i = 0; i < r->n; i++)
        fprintf(f, ",amplitude_%s", r->state_names[i]);
    for (int i = 0; i < r->n; i++)
        fprintf(f, ",re_%d,im_%d", i, i);
    fputc('\n', f);
    for (size_t k = 0; k < r->npoints; k++) {
        const shimmy_bif_point *p = &r->points[k];
        fprintf(f, "%d,%s,%s,%d", p->branch,
                shimmy_branch_kind_name(r->branches[p->branch].kind),
                shimmy_point_type_name(p->type), p->stable);
        put(f, p->par[0]);
        put(f, p->par[1]);
        put(f, p->period);
        put(f, p->norm);
        for (int i = 0; i < r->n; i++)
            put(f, p->state[i]);
        for (int i = 0; i < r->n; i++)
            put(f, p->amplitude[i]);
        for (int i = 0; i < r->n; i++) {
            put(f, p->multiplier_re[i]);
            put(f, p->multiplier_im[i]);
        }
        fputc('\n', f);
    }
    return shimmy_file_commit(f, tmp, path, err);
}

static int write_grid(const char *path, const shimmy_bifurcation *r, shimmy_error *err)
{
    char tmp[4200];
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err->status;
    fprintf(f, "%s,%s,max_real_part,stable\n", r->param[0], r->param[1]);
    for (int i = 0; i < r->grid_n1; i++)
        for (int j = 0; j < r->grid_n2; j++) {
            double m = r->grid_max_real[i * r->grid_n2 + j];
            shimmy_fprint_double(f, r->grid_p1[i]);
            put(f, r->grid_p2[j]);
            put(f, m);
            fprintf(f, ",%d\n", isnan(m) ? -1 : m < 0);
        }
    return shimmy_file_commit(f, tmp, path, err);
}

static void add_number(cJSON *o, const char *key, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(o, key, v);
    else
        cJSON_AddNullToObject(o, key);
}

static cJSON *point_json(const shimmy_bifurcation *r, const shimmy_bif_point *p)
{
    const shimmy_bif_branch *b = &r->branches[p->branch];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", shimmy_point_type_name(p->type));
    cJSON_AddNumberToObject(o, "branch", p->branch);
    cJSON_AddStringToObject(o, "kind", shimmy_branch_kind_name(b->kind));
    add_number(o, r->param[0], p->par[0]);
    if (r->param[1][0])
        add_number(o, r->param[1], p->par[1]);
    add_number(o, "period", p->period);
    add_number(o, "frequency_hz", p->period > 0 ? 1 / p->period : NAN);
    if (p->stable >= 0)
        cJSON_AddBoolToObject(o, "stable", p->stable);
    cJSON *st = cJSON_AddObjectToObject(o, b->kind == SHIMMY_BRANCH_CYCLES ? "mean" : "state");
    cJSON *am = b->kind == SHIMMY_BRANCH_CYCLES ? cJSON_AddObjectToObject(o, "amplitude") : NULL;
    cJSON *ev = cJSON_AddArrayToObject(o, b->kind == SHIMMY_BRANCH_CYCLES ? "floquet_multipliers"
                                                                          : "eigenvalues");
    for (int i = 0; i < r->n; i++) {
        add_number(st, r->state_names[i], p->state[i]);
        if (am)
            add_number(am, r->state_names[i], p->amplitude[i]);
        if (isnan(p->multiplier_re[i]))
            continue;
        cJSON *c = cJSON_CreateArray();
        cJSON_AddItemToArray(c, cJSON_CreateNumber(p->multiplier_re[i]));
        cJSON_AddItemToArray(c, cJSON_CreateNumber(p->multiplier_im[i]));
        cJSON_AddItemToArray(ev, c);
    }
    return o;
}

static cJSON *result_json(const shimmy_bifurcation *r, const char *config, const char *command)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "model", shimmy_field_model_name(r->model));
    cJSON *pa = cJSON_AddArrayToObject(root, "parameters");
    for (int k = 0; k < 2 && r->param[k][0]; k++)
        cJSON_AddItemToArray(pa, cJSON_CreateString(r->param[k]));
    cJSON *sn = cJSON_AddArrayToObject(root, "states");
    for (int i = 0; i < r->n; i++)
        cJSON_AddItemToArray(sn, cJSON_CreateString(r->state_names[i]));
    cJSON *sp = cJSON_AddArrayToObject(root, "special_points");
    for (size_t k = 0; k < r->npoints; k++) {
        const shimmy_bif_point *p = &r->points[k];
        int first = k == r->branches[p->branch].first;
        /* the curves' start repeats the point they start from; every other point is regular */
        if (p->type != SHIMMY_POINT_REGULAR && !(first && p->type == SHIMMY_POINT_EP))
            cJSON_AddItemToArray(sp, point_json(r, p));
    }
    cJSON *br = cJSON_AddArrayToObject(root, "branches");
    for (size_t b = 0; b < r->nbranches; b++) {
        const shimmy_bif_branch *x = &r->branches[b];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "kind", shimmy_branch_kind_name(x->kind));
        cJSON_AddNumberToObject(o, "from_point", x->from_point);
        cJSON_AddNumberToObject(o, "points", (double)x->count);
        cJSON_AddBoolToObject(o, "ended", x->ended);
        cJSON_AddStringToObject(o, "message", x->message);
        cJSON_AddItemToArray(br, o);
    }
    cJSON_AddNumberToObject(root, "auto_seconds", r->auto_seconds);
    cJSON *run = cJSON_AddObjectToObject(root, "run");
    cJSON_AddStringToObject(run, "config", config ? config : "RG-1 (built in)");
    cJSON_AddStringToObject(run, "shimmy_version", shimmy_version());
    if (command)
        cJSON_AddStringToObject(run, "command", command);
    return root;
}

static int write_json(const char *path, const shimmy_bifurcation *r, const char *config,
                      const char *command, shimmy_error *err)
{
    cJSON *root = result_json(r, config, command);
    char *text = root ? cJSON_Print(root) : NULL;
    cJSON_Delete(root);
    return io_write_text(path, text, err);
}

int shimmy_write_bifurcation_files(const char *dir, const shimmy_bifurcation *res,
                                   const char *config, const char *command, shimmy_error *err)
{
    shimmy_error local;
    if (!err)
        err = &local;
    if (!res->nbranches)
        return shimmy_error_set(err, SHIMMY_EINVAL, "bifurcation files: an empty analysis");
    char path[4200];
    int rc = join(path, sizeof path, dir, "bifurcation.csv", err);
    if (!rc)
        rc = write_csv(path, res, err);
    if (!rc)
        rc = join(path, sizeof path, dir, "bifurcation.json", err);
    if (!rc)
        rc = write_json(path, res, config, command, err);
    if (!rc && res->grid_n1 > 0 && !(rc = join(path, sizeof path, dir, "bifurcation_grid.csv", err)))
        rc = write_grid(path, res, err);
    return rc;
}
