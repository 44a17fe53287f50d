/* What the two importers of the tests (fmi_import.c, FMI 2.0; fmi3_import.c, FMI 3.0) share:
 * strings and numbers of modelDescription.xml, libxml2 helpers, the report of broken rules,
 * the FMU's archive unpacked into a fresh temporary directory (minizip) and removed again,
 * dlopen, and the log that keeps what an FMU said. Not an API of its own: the importers'
 * headers are what the tests include. */
#ifndef SHIMMY_TEST_FMI_COMMON_H
#define SHIMMY_TEST_FMI_COMMON_H

#include <stddef.h>

struct _xmlNode; /* libxml2's xmlNode */
struct _xmlDoc;  /* libxml2's xmlDoc */

/* ---- strings, numbers --------------------------------------------------------------------- */

/* A malloc'd copy of s; NULL for NULL (or out of memory). */
char *fmi_strdup(const char *s);
/* snprintf into err (nothing if err is NULL or errsize 0). */
void fmi_seterr(char *err, size_t errsize, const char *fmt, ...);
/* XML white space: ' ', '\t', '\n', '\r'. */
int fmi_is_space(char c);
/* Whole-string numbers (surrounding white space allowed); 0 on success, -1 otherwise. */
int fmi_read_double(const char *s, double *out);
int fmi_read_ll(const char *s, long long *out);
int fmi_read_ull(const char *s, unsigned long long *out); /* no sign */
/* xs:boolean: 1 true, 0 false, -1 neither (or NULL). */
int fmi_read_bool(const char *s);
/* A C identifier (what a modelIdentifier must be); 0 for NULL. */
int fmi_c_identifier(const char *s);
/* The index of s in names[0..n), `absent` if s is NULL, `bad` if not found. */
int fmi_lookup(const char *s, const char *const *names, int n, int absent, int bad);

/* ---- XML ------------------------------------------------------------------------------------ */

/* The attribute's value as a malloc'd string, NULL if absent. */
char *fmi_xml_attr(struct _xmlNode *n, const char *name);
/* An element called name. */
int fmi_xml_is(const struct _xmlNode *n, const char *name);
/* How many children of parent are elements called name. */
size_t fmi_xml_count(struct _xmlNode *parent, const char *name);
/* modelDescription.xml read from path (xml NULL) or from xml[0..len): the document, or NULL
 * and a message in err (not well-formed; too large). err is cleared first. */
struct _xmlDoc *fmi_xml_read(const char *path, const char *xml, size_t len, char *err,
                             size_t errsize);

/* ---- the report of broken rules -------------------------------------------------------------- */

typedef struct {
    char *buf;
    size_t size, len;
    int count; /* problems found */
} fmi_findings;

/* One broken rule: counted, and appended to buf after "; " (cut at size). */
void fmi_problem(fmi_findings *f, const char *fmt, ...);

/* ---- files, libraries ------------------------------------------------------------------------ */

/* A fresh directory $TMPDIR/<prefix>.XXXXXX (/tmp without TMPDIR), its real path malloc'd into
 * *dir, with the archive zip unpacked into it (members that would leave it are refused). 0;
 * else -1, a message, nothing left behind and *dir NULL. */
int fmi_unpack_temp(const char *zip, const char *prefix, char **dir, char *err, size_t errsize);
/* Removes a directory and everything below it (no symbolic link is followed); NULL is allowed. */
void fmi_remove_tree(const char *dir);
/* dlopen(path, RTLD_NOW | RTLD_LOCAL); on failure NULL and "dlopen: <why>" in err. */
void *fmi_dlopen(const char *path, char *err, size_t errsize);

/* ---- the log: what the FMU said -------------------------------------------------------------- */

typedef struct {
    int count;       /* messages received */
    int errors;      /* with status Error or Fatal */
    int echo;        /* also print every message to stderr */
    int last_status; /* an fmi2Status or fmi3Status */
    char last_category[64];
    char last[1024]; /* the last message */
} fmi_log;

/* Keeps a message: counted (as an error if is_error), kept as the last one. */
void fmi_log_note(fmi_log *log, int status, int is_error, const char *category,
                  const char *message);
/* Zeroes the log but for echo. */
void fmi_log_reset(fmi_log *log);

#endif
