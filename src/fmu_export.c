/* The FMU of a configuration (docs/fmu.md): modelDescription.xml, the FMU binary built
 * with the library (src/fmu/), the effective configuration and the FMU's settings as
 * resources, a documentation page; zipped (minizip) under a temporary name, synced, renamed. */
#define _GNU_SOURCE /* dladdr */
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <zip.h>

#include "fmu_internal.h"
#include "io_internal.h"

#ifndef SHIMMY_FMU_BINARY_INSTALL
#define SHIMMY_FMU_BINARY_INSTALL ""
#endif
#ifndef SHIMMY_FMU_BINARY_FROM_BIN /* from an installed program's directory */
#define SHIMMY_FMU_BINARY_FROM_BIN "../lib/shimmy/fmi2/shimmy_fmi2.so"
#endif

static const char fmu_anchor = 0; /* an object of this library, to find where it lies */

const char *shimmy_fmu_binary(void)
{
    static _Thread_local char found[4200];
    const char *rel[3] = {"shimmy/fmi2/shimmy_fmi2.so", "shimmy_fmi2.so",
                          SHIMMY_FMU_BINARY_FROM_BIN};
    return io_companion(&fmu_anchor, "SHIMMY_FMU_BINARY", rel, SHIMMY_FMU_BINARY_INSTALL, R_OK, 0,
                        found, sizeof found);
}

static int valid_identifier(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > 64 || !(s[0] == '_' || (s[0] >= 'A' && s[0] <= 'Z') || (s[0] >= 'a' && s[0] <= 'z')))
        return 0;
    for (size_t i = 1; i < n; i++)
        if (!(s[i] == '_' || (s[i] >= 'A' && s[i] <= 'Z') || (s[i] >= 'a' && s[i] <= 'z') ||
              (s[i] >= '0' && s[i] <= '9')))
            return 0;
    return 1;
}

static int options_check(const shimmy_fmu_options *opt, const char **id, shimmy_error *err)
{
    int v = opt ? opt->fmi_version : 2;
    if (v != 0 && v != 2 && v != 3)
        return shimmy_error_set(err, SHIMMY_EINVAL, "fmu: FMI version %d: expected 2 or 3", v);
    *id = opt && opt->identifier ? opt->identifier : "shimmy_gear";
    if (!valid_identifier(*id))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "fmu: model identifier '%s': expected a C identifier of at most "
                                "64 characters (letters, digits, _; not starting with a digit)",
                                *id);
    return SHIMMY_OK;
}

static int config_text(const shimmy_config *cfg, char **text, size_t *len, shimmy_config *out,
                       shimmy_error *err);

static int fmi_of(const shimmy_fmu_options *opt)
{
    return opt && opt->fmi_version == 3 ? 3 : 2;
}

static int write_description(FILE *f, const shimmy_config *cfg, const fmu_layout *l,
                             const char *id, const char *name)
{
    return l->fmi == 3 ? fmu_write_description3(f, cfg, l, id, name)
                       : fmu_write_description(f, cfg, l, id, name);
}

int shimmy_fmu_write_description(FILE *out, const shimmy_config *cfg,
                                 const shimmy_fmu_options *opt, shimmy_error *err)
{
    const char *id;
    fmu_layout l;
    char *ini = NULL;
    size_t nini = 0;
    shimmy_config fcfg;
    int rc = options_check(opt, &id, err);
    if (!rc)
        rc = config_text(cfg, &ini, &nini, &fcfg, err);
    free(ini);
    if (!rc)
        rc = fmu_layout_make(&fcfg, opt ? opt->airframe_inputs : 1, fmi_of(opt), &l, err);
    if (rc)
        return rc;
    rc = write_description(out, &fcfg, &l, id, opt && opt->model_name ? opt->model_name : id);
    fmu_layout_free(&l);
    return rc ? shimmy_error_set(err, rc, "fmu: modelDescription.xml: write failed") : SHIMMY_OK;
}

/* The FMU's configuration (*out, what its resources read back to) and its text. */
static int config_text(const shimmy_config *cfg, char **text, size_t *len, shimmy_config *out,
                       shimmy_error *err)
{
    unsigned char *used = malloc((size_t)shimmy_param_count());
    *text = NULL;
    if (!used)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
    int rc = fmu_config_text(cfg, text, len, used, out, err);
    free(used);
    return rc;
}

static int slurp(const char *path, char **data, size_t *size, shimmy_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return shimmy_error_set(err, SHIMMY_EIO, "fmu: cannot read the FMU binary %s: %s", path,
                                strerror(errno));
    FILE *m = open_memstream(data, size);
    char buf[65536];
    size_t n;
    while (m && (n = fread(buf, 1, sizeof buf, f)) > 0)
        fwrite(buf, 1, n, m);
    int bad = ferror(f);
    fclose(f);
    if (!m || fclose(m) != 0 || bad) {
        if (m)
            free(*data);
        return shimmy_error_set(err, SHIMMY_EIO, "fmu: cannot read the FMU binary %s", path);
    }
    return SHIMMY_OK;
}

static void html_table(FILE *f, const fmu_layout *l, const char *causality)
{
    fputs("<table><tr><th>name</th><th>unit</th><th>meaning</th></tr>\n", f);
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        if (strcmp(v->causality, causality) != 0)
            continue;
        fprintf(f, "<tr><td><code>%s</code></td><td>%s</td><td>", v->name, v->unit ? v->unit : "");
        for (const char *c = v->description ? v->description : ""; *c; c++)
            fputs(*c == '<' ? "&lt;" : *c == '>' ? "&gt;" : *c == '&' ? "&amp;" : (char[2]){*c, 0}, f);
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
}

static int documentation(const fmu_layout *l, const char *id, char **text, size_t *len)
{
    FILE *f = open_memstream(text, len);
    if (!f)
        return 1;
    fprintf(f, "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>%s</title></head>"
               "<body>\n<h1>%s: a landing gear at touchdown (shimmy %s)</h1>\n", id, id,
            SHIMMY_VERSION_STRING);
    fputs("<p>The gear of shimmy's model (docs/model.md): the wheel's spin-up and the gear's "
          "vibrations under multi-component (slip and spin) dry friction of an elliptic contact "
          "spot. FMI Model Exchange and Co-Simulation (CVODE inside). Forces and torques "
          "on the airframe are those of the outputs <code>attachment.*</code>, aircraft frame "
          "x forward, y left, z up. The configuration is <code>resources/config.ini</code>; "
          "every key of it is a parameter.</p>\n", f);
    if (l->airframe_inputs)
        fputs("<p>The airframe closes the loop: give the attachment's height and vertical "
              "velocity (<code>attachment_z</code>, <code>attachment_vz</code>) and apply "
              "<code>attachment.vertical</code> to the airframe.</p>\n", f);
    fputs("<h2>Inputs</h2>\n", f);
    html_table(f, l, "input");
    fputs("<h2>Outputs</h2>\n", f);
    html_table(f, l, "output");
    fputs("</body></html>\n", f);
    return fclose(f) != 0;
}

typedef struct {
    const char *name;
    const char *data;
    size_t size;
    unsigned mode;
} zip_entry;

static int zip_write(const char *path, const zip_entry *e, int n, shimmy_error *err)
{
    zipFile zf = zipOpen64(path, APPEND_STATUS_CREATE);
    if (!zf)
        return shimmy_error_set(err, SHIMMY_EIO, "fmu: cannot create %s: %s", path,
                                strerror(errno));
    int bad = 0;
    for (int i = 0; i < n && !bad; i++) {
        zip_fileinfo zi;
        memset(&zi, 0, sizeof zi);
        zi.tmz_date.tm_year = 2026; /* a fixed date: the same FMU from the same input */
        zi.tmz_date.tm_mday = 1;
        zi.external_fa = (unsigned long)e[i].mode << 16;
        /* made by Unix (3), so that the binary's mode is kept */
        bad = zipOpenNewFileInZip4_64(zf, e[i].name, &zi, NULL, 0, NULL, 0, NULL, Z_DEFLATED,
                                      Z_DEFAULT_COMPRESSION, 0, -MAX_WBITS, DEF_MEM_LEVEL,
                                      Z_DEFAULT_STRATEGY, NULL, 0, (3 << 8) | 20, 0, 0) != ZIP_OK;
        if (!bad && e[i].size)
            bad = zipWriteInFileInZip(zf, e[i].data, (unsigned)e[i].size) != ZIP_OK;
        if (!bad)
            bad = zipCloseFileInZip(zf) != ZIP_OK;
    }
    if (zipClose(zf, NULL) != ZIP_OK)
        bad = 1;
    int fd = bad ? -1 : open(path, O_RDONLY);
    if (fd >= 0) {
        bad = fsync(fd) != 0;
        close(fd);
    }
    if (bad || fd < 0)
        return shimmy_error_set(err, SHIMMY_EIO, "fmu: write of %s failed: %s", path,
                                errno ? strerror(errno) : "zip error");
    return SHIMMY_OK;
}

/* Zipped to path's temporary name (synced), renamed, its directory synced (io.c). */
static int pack(const char *path, const zip_entry *e, int n, shimmy_error *err)
{
    char tmp[4200];
    if (io_temp_begin(path, tmp, sizeof tmp) != 0)
        return shimmy_error_set(err, SHIMMY_EINVAL, "fmu: output path too long: %s", path);
    int rc = zip_write(tmp, e, n, err);
    if (rc) {
        io_temp_drop(tmp);
        return rc;
    }
    return io_rename_durable(tmp, path, err);
}

int shimmy_fmu_export(const shimmy_config *cfg, const shimmy_fmu_options *opt, const char *path,
                      shimmy_error *err)
{
    const char *id, *binary = opt && opt->binary ? opt->binary : shimmy_fmu_binary();
    int airframe = opt ? opt->airframe_inputs : 1;
    int rc = options_check(opt, &id, err);
    if (rc)
        return rc;
    if (cfg->contact.stick == SHIMMY_STICK_SETVALUED)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "fmu: [contact] stick = setvalued has no smooth right-hand side "
                                "for Model Exchange: expected stick = regularised (the FMU "
                                "offers both interfaces)");
    if (!binary)
        return shimmy_error_set(err, SHIMMY_EIO,
                                "fmu: no FMU binary (shimmy_fmi2.so) found: expected it "
                                "installed with shimmy, or its path in SHIMMY_FMU_BINARY");
    fmu_layout l;
    char *xml = NULL, *ini = NULL, *so = NULL, *doc = NULL, binpath[128];
    size_t nxml = 0, nini = 0, nso = 0, ndoc = 0;
    shimmy_config fcfg; /* what the resources read back to: the FMU's configuration */
    if ((rc = config_text(cfg, &ini, &nini, &fcfg, err)) != SHIMMY_OK)
        return rc;
    if ((rc = fmu_layout_make(&fcfg, airframe, fmi_of(opt), &l, err)) != SHIMMY_OK) {
        free(ini);
        return rc;
    }
    char settings[128];
    snprintf(settings, sizeof settings, "[fmu]\nairframe = %s\nfmi = %d\n",
             l.airframe_inputs ? "inputs" : "internal", l.fmi);
    snprintf(binpath, sizeof binpath, "binaries/%s/%s.so",
             l.fmi == 3 ? "x86_64-linux" : "linux64", id);
    FILE *f = open_memstream(&xml, &nxml);
    rc = f ? write_description(f, &fcfg, &l, id, opt && opt->model_name ? opt->model_name : id)
           : SHIMMY_ENOMEM;
    if (f && fclose(f) != 0)
        rc = SHIMMY_ENOMEM;
    if (rc)
        rc = shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
    if (!rc)
        rc = slurp(binary, &so, &nso, err);
    if (!rc && documentation(&l, id, &doc, &ndoc))
        rc = shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
    if (!rc) {
        const zip_entry e[] = {{"modelDescription.xml", xml, nxml, 0100644},
                               {binpath, so, nso, 0100755},
                               {"resources/" FMU_RESOURCE_CONFIG, ini, nini, 0100644},
                               {"resources/" FMU_RESOURCE_SETTINGS, settings, strlen(settings), 0100644},
                               {"documentation/index.html", doc, ndoc, 0100644}};
        rc = pack(path, e, 5, err);
    }
    free(xml);
    free(ini);
    free(so);
    free(doc);
    fmu_layout_free(&l);
    return rc;
}
