/* ytree.c: YAML text (at most 16 MiB, one document) as a tree of maps,
 * lists and scalars, each node with its file, line and column, built from
 * libyaml's events; aliases, anchors, duplicate keys, non-scalar keys and
 * nesting deeper than 64 are refused. Also the --set overrides: a value
 * put at a dotted path, creating maps on the way. */
#include "ytree.h"
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

typedef struct {
    yaml_parser_t p;
    const char *file;
    cl_error *err;
    int depth; /* lists and maps open around the node being built */
} builder;

static cl_ynode *node_new(cl_ykind kind, const char *file, const yaml_mark_t *m)
{
    cl_ynode *n = calloc(1, sizeof *n);
    if (!n) return NULL;
    n->kind = kind;
    n->file = file;
    n->line = (int)m->line + 1;
    n->column = (int)m->column + 1;
    return n;
}

static void node_free(cl_ynode *n)
{
    if (!n) return;
    free(n->text);
    for (size_t k = 0; k < n->n; k++) {
        if (n->keys) free(n->keys[k]);
        node_free(n->items[k]);
    }
    free(n->keys);
    free(n->key_line);
    free(n->key_column);
    free(n->items);
    free(n);
}

static int node_append(cl_ynode *parent, char *key, int kl, int kc, cl_ynode *child)
{
    size_t m = parent->n + 1;
    cl_ynode **items = realloc(parent->items, m * sizeof *items);
    if (!items) return -1;
    parent->items = items;
    if (parent->kind == CL_Y_MAP) {
        char **keys = realloc(parent->keys, m * sizeof *keys);
        if (!keys) return -1;
        parent->keys = keys;
        int *a = realloc(parent->key_line, m * sizeof *a);
        if (!a) return -1;
        parent->key_line = a;
        if (!(a = realloc(parent->key_column, m * sizeof *a))) return -1;
        parent->key_column = a;
        parent->keys[parent->n] = key;
        parent->key_line[parent->n] = kl;
        parent->key_column[parent->n] = kc;
    }
    parent->items[parent->n] = child;
    parent->n = m;
    return 0;
}

static int parse_error(builder *b)
{
    const yaml_parser_t *p = &b->p;
    yaml_mark_t m = p->problem_mark;
    if (p->error == YAML_MEMORY_ERROR)
        return cl_fail(b->err, CL_ENOMEM, "out of memory reading YAML");
    return cl_fail_at(b->err, CL_EINPUT, b->file, (int)m.line + 1, (int)m.column + 1,
                      "YAML syntax error: %s%s%s", p->problem ? p->problem : "malformed document",
                      p->context ? " " : "", p->context ? p->context : "");
}

static int fail_mark(builder *b, const yaml_mark_t *m, const char *msg)
{
    return cl_fail_at(b->err, CL_EINPUT, b->file, (int)m->line + 1, (int)m->column + 1, "%s", msg);
}

static int build(builder *b, yaml_event_t *ev, cl_ynode **out);

static int build_scalar(builder *b, const yaml_event_t *ev, cl_ynode **out)
{
    if (ev->data.scalar.anchor)
        return fail_mark(b, &ev->start_mark, "YAML anchors are not supported (write the value out)");
    cl_ynode *n = node_new(CL_Y_SCALAR, b->file, &ev->start_mark);
    if (!n) return cl_fail(b->err, CL_ENOMEM, "out of memory");
    n->text = strdup((const char *)ev->data.scalar.value);
    n->plain = ev->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
    if (!n->text) {
        node_free(n);
        return cl_fail(b->err, CL_ENOMEM, "out of memory");
    }
    *out = n;
    return 0;
}

/* A map's key, from event *e (deleted here), and the event of its value
 * into *e; *key is malloc'd. */
static int read_key(builder *b, const cl_ynode *map, yaml_event_t *e, char **key, int *kl,
                    int *kc)
{
    int rc = 0;
    *key = NULL;
    *kl = (int)e->start_mark.line + 1;
    *kc = (int)e->start_mark.column + 1;
    if (e->type != YAML_SCALAR_EVENT)
        rc = fail_mark(b, &e->start_mark, "a key must be a plain name, not a list or map");
    else if (cl_ymap_get(map, (const char *)e->data.scalar.value))
        rc = cl_fail_at(b->err, CL_EINPUT, b->file, *kl, *kc, "duplicate key '%s'",
                        (const char *)e->data.scalar.value);
    else if (!(*key = strdup((const char *)e->data.scalar.value)))
        rc = cl_fail(b->err, CL_ENOMEM, "out of memory");
    yaml_event_delete(e);
    if (rc) return rc;
    if (!yaml_parser_parse(&b->p, e)) {
        free(*key);
        *key = NULL;
        return parse_error(b);
    }
    return 0;
}

/* Reads the entries of list or map n up to its end event. */
static int build_entries(builder *b, cl_ynode *n)
{
    const int is_map = n->kind == CL_Y_MAP;
    for (;;) {
        yaml_event_t e;
        if (!yaml_parser_parse(&b->p, &e)) return parse_error(b);
        if (e.type == YAML_SEQUENCE_END_EVENT || e.type == YAML_MAPPING_END_EVENT) {
            yaml_event_delete(&e);
            return 0;
        }
        char *key = NULL;
        int kl = 0, kc = 0;
        if (is_map) {
            int rc = read_key(b, n, &e, &key, &kl, &kc);
            if (rc) return rc;
        }
        cl_ynode *child;
        int rc = build(b, &e, &child);
        yaml_event_delete(&e);
        if (rc == 0 && node_append(n, key, kl, kc, child) != 0) {
            node_free(child);
            rc = cl_fail(b->err, CL_ENOMEM, "out of memory");
        }
        if (rc) {
            if (rc != CL_ENOMEM || key) free(key);
            return rc;
        }
    }
}

static int build_collection(builder *b, const yaml_event_t *ev, cl_ynode **out)
{
    int is_map = ev->type == YAML_MAPPING_START_EVENT;
    if ((is_map ? ev->data.mapping_start.anchor : ev->data.sequence_start.anchor))
        return fail_mark(b, &ev->start_mark, "YAML anchors are not supported (write the value out)");
    if (b->depth >= CL_YAML_MAX_DEPTH)
        return cl_fail_at(b->err, CL_EINPUT, b->file, (int)ev->start_mark.line + 1,
                          (int)ev->start_mark.column + 1, "lists and maps nested deeper than %d levels",
                          CL_YAML_MAX_DEPTH);
    cl_ynode *n = node_new(is_map ? CL_Y_MAP : CL_Y_SEQ, b->file, &ev->start_mark);
    if (!n) return cl_fail(b->err, CL_ENOMEM, "out of memory");
    b->depth++;
    int rc = build_entries(b, n);
    if (rc) {
        node_free(n);
        return rc;
    }
    b->depth--;
    *out = n;
    return 0;
}

/* Reads one node whose first event is *ev (consumed by the caller). */
static int build(builder *b, yaml_event_t *ev, cl_ynode **out)
{
    *out = NULL;
    switch (ev->type) {
        case YAML_ALIAS_EVENT:
            return fail_mark(b, &ev->start_mark,
                             "YAML aliases are not supported (write the value out)");
        case YAML_SCALAR_EVENT: return build_scalar(b, ev, out);
        case YAML_SEQUENCE_START_EVENT:
        case YAML_MAPPING_START_EVENT: return build_collection(b, ev, out);
        default: return fail_mark(b, &ev->start_mark, "unexpected YAML event");
    }
}

/* Parses a stream holding at most one document. */
static int load(builder *b, cl_ynode **root)
{
    *root = NULL;
    int rc = 0, docs = 0;
    for (;;) {
        yaml_event_t e;
        if (!yaml_parser_parse(&b->p, &e)) return parse_error(b);
        yaml_event_type_t t = e.type;
        if (t == YAML_STREAM_END_EVENT) {
            yaml_event_delete(&e);
            break;
        }
        if (t == YAML_DOCUMENT_START_EVENT && ++docs > 1) {
            rc = cl_fail_at(b->err, CL_EINPUT, b->file, (int)e.start_mark.line + 1,
                            (int)e.start_mark.column + 1, "only one YAML document is allowed here");
            yaml_event_delete(&e);
            break;
        }
        if (t == YAML_SCALAR_EVENT || t == YAML_SEQUENCE_START_EVENT ||
            t == YAML_MAPPING_START_EVENT || t == YAML_ALIAS_EVENT) {
            rc = build(b, &e, root);
            yaml_event_delete(&e);
            if (rc) break;
            continue;
        }
        yaml_event_delete(&e);
    }
    if (rc) {
        node_free(*root);
        *root = NULL;
    }
    return rc;
}

/* Parses doc->text (doc->len bytes) into doc->root; on failure the error gets
 * its line's text and doc is freed. */
static int parse_text(cl_ydoc *doc, cl_error *err)
{
    builder b = {.file = doc->file, .err = err};
    if (!yaml_parser_initialize(&b.p)) {
        cl_ydoc_free(doc);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    yaml_parser_set_input_string(&b.p, (const unsigned char *)doc->text, doc->len);
    int rc = load(&b, &doc->root);
    yaml_parser_delete(&b.p);
    if (rc) {
        cl_ydoc_error_context(doc, err);
        cl_ydoc_free(doc);
    }
    return rc;
}

int cl_ydoc_load_string(cl_ydoc *doc, const char *text, const char *name, cl_error *err)
{
    memset(doc, 0, sizeof *doc);
    doc->file = strdup(name);
    doc->len = strlen(text);
    doc->text = strdup(text);
    if (!doc->file || !doc->text) {
        cl_ydoc_free(doc);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    return parse_text(doc, err);
}

int cl_ydoc_load_file(cl_ydoc *doc, const char *path, cl_error *err)
{
    memset(doc, 0, sizeof *doc);
    FILE *f = fopen(path, "rb");
    if (!f) return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
    /* read once, to the end (a pipe cannot be read twice), within the limit */
    size_t cap = 4096, len = 0;
    char *text = malloc(cap);
    while (text) {
        if (len + 1 == cap) {
            if (cap > CL_YAML_MAX_BYTES) break;
            char *t = realloc(text, 2 * cap);
            if (!t) {
                free(text);
                text = NULL;
                break;
            }
            text = t;
            cap *= 2;
        }
        size_t got = fread(text + len, 1, cap - 1 - len, f);
        len += got;
        if (got == 0) break;
    }
    int rerr = ferror(f);
    fclose(f);
    if (!text) return cl_fail(err, CL_ENOMEM, "out of memory");
    if (rerr) {
        free(text);
        return cl_fail_at(err, CL_EIO, path, 0, 0, "cannot read: %s", strerror(errno));
    }
    if (len > CL_YAML_MAX_BYTES) {
        free(text);
        return cl_fail_at(err, CL_EINPUT, path, 0, 0, "larger than %u bytes", CL_YAML_MAX_BYTES);
    }
    text[len] = 0;
    doc->file = strdup(path);
    if (!doc->file) {
        free(text);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    doc->text = text;
    doc->len = len;
    return parse_text(doc, err);
}

void cl_ydoc_error_context(const cl_ydoc *doc, cl_error *err)
{
    if (!err || !doc || !doc->text || !doc->file || err->line <= 0 || err->context[0] ||
        strcmp(err->file, doc->file) != 0)
        return;
    const char *p = doc->text, *end = doc->text + doc->len;
    for (int n = 1; n < err->line && p < end; n++) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        if (!nl) return;
        p = nl + 1;
    }
    size_t l = strcspn(p, "\r\n");
    if (l >= sizeof err->context) l = sizeof err->context - 1;
    memcpy(err->context, p, l);
    err->context[l] = 0;
}

void cl_ydoc_free(cl_ydoc *doc)
{
    node_free(doc->root);
    free(doc->file);
    free(doc->text);
    for (size_t k = 0; k < doc->nset; k++) free(doc->set_names[k]);
    free(doc->set_names);
    memset(doc, 0, sizeof *doc);
}

cl_ynode *cl_ymap_get(const cl_ynode *map, const char *key)
{
    if (!map || map->kind != CL_Y_MAP) return NULL;
    for (size_t k = 0; k < map->n; k++)
        if (strcmp(map->keys[k], key) == 0) return map->items[k];
    return NULL;
}

/* Points n and everything under it at file, with no line (a --set value) */
static void retarget(cl_ynode *n, const char *file)
{
    n->file = file;
    n->line = n->column = 0;
    for (size_t k = 0; k < n->n; k++) {
        if (n->kind == CL_Y_MAP) n->key_line[k] = n->key_column[k] = 0;
        retarget(n->items[k], file);
    }
}

cl_ynode *cl_ynode_copy(const cl_ynode *n)
{
    if (!n) return NULL;
    cl_ynode *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    *c = *n;
    c->text = NULL;
    c->keys = NULL;
    c->key_line = NULL;
    c->key_column = NULL;
    c->items = NULL;
    c->n = 0;
    if (n->text && !(c->text = strdup(n->text))) {
        node_free(c);
        return NULL;
    }
    for (size_t k = 0; k < n->n; k++) {
        cl_ynode *child = cl_ynode_copy(n->items[k]);
        char *key = n->kind == CL_Y_MAP ? strdup(n->keys[k]) : NULL;
        if (!child || (n->kind == CL_Y_MAP && !key) ||
            node_append(c, key, n->kind == CL_Y_MAP ? n->key_line[k] : 0,
                        n->kind == CL_Y_MAP ? n->key_column[k] : 0, child) != 0) {
            free(key);
            node_free(child);
            node_free(c);
            return NULL;
        }
    }
    return c;
}

void cl_ynode_free(cl_ynode *n) { node_free(n); }

/* Puts val (owned) at the dotted path, creating maps on the way. */
static int put_at_path(cl_ydoc *doc, const char *path, cl_ynode *val, cl_error *err)
{
    if (!doc->root) {
        yaml_mark_t m = {0, 0, 0};
        doc->root = node_new(CL_Y_MAP, doc->file, &m);
        if (!doc->root) {
            node_free(val);
            return cl_fail(err, CL_ENOMEM, "out of memory");
        }
    }
    cl_ynode *cur = doc->root;
    val->placed = 1;
    char *p = strdup(path);
    if (!p) {
        node_free(val);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    char *save = NULL;
    char *tok = strtok_r(p, ".", &save);
    int rc = 0;
    while (tok) {
        char *next = strtok_r(NULL, ".", &save);
        if (cur->kind != CL_Y_MAP) {
            rc = cl_fail_at(err, CL_EINPUT, val->file, val->line, val->column,
                            "%s: '%s' is not a map in the scene", path, tok);
            break;
        }
        size_t k;
        for (k = 0; k < cur->n && strcmp(cur->keys[k], tok) != 0; k++) {}
        if (!next) {
            if (k < cur->n) {
                node_free(cur->items[k]);
                cur->items[k] = val;
            } else {
                char *key = strdup(tok);
                if (!key || node_append(cur, key, val->line, val->column, val) != 0) {
                    free(key);
                    rc = cl_fail(err, CL_ENOMEM, "out of memory");
                    break;
                }
            }
            val = NULL;
            break;
        }
        if (k == cur->n) {
            yaml_mark_t m = {0, 0, 0};
            cl_ynode *child = node_new(CL_Y_MAP, val->file, &m);
            if (child) {
                child->line = val->line;
                child->column = val->column;
                child->placed = 1;
            }
            char *key = strdup(tok);
            if (!child || !key || node_append(cur, key, val->line, val->column, child) != 0) {
                free(key);
                node_free(child);
                rc = cl_fail(err, CL_ENOMEM, "out of memory");
                break;
            }
        }
        cur = cur->items[k];
        tok = next;
    }
    free(p);
    node_free(val);
    return rc;
}

int cl_ydoc_set_node(cl_ydoc *doc, const char *path, const cl_ynode *value, cl_error *err)
{
    cl_ynode *val = cl_ynode_copy(value);
    if (!val) return cl_fail(err, CL_ENOMEM, "out of memory");
    return put_at_path(doc, path, val, err);
}

int cl_ydoc_set(cl_ydoc *doc, const char *path, const char *text, cl_error *err)
{
    if (!path[0])
        return cl_fail_at(err, CL_EINPUT, "--set", 0, 0,
                          "empty key path (expected key.path=value)");
    cl_ydoc vd;
    char name[200];
    const int tl = (int)strlen(text);
    snprintf(name, sizeof name, "--set %.100s=%.*s%s", path, tl > 60 ? 57 : tl, text,
             tl > 60 ? "..." : "");
    int rc = cl_ydoc_load_string(&vd, text, name, err);
    if (rc) {
        if (err && !strcmp(err->file, name)) err->line = err->column = 0; /* one argument */
        return rc;
    }
    cl_ynode *val = vd.root;
    vd.root = NULL;
    if (!val) { /* an empty value is an empty string */
        yaml_mark_t m = {0, 0, 0};
        val = node_new(CL_Y_SCALAR, NULL, &m);
        if (val) val->text = strdup("");
    }
    if (!val) {
        cl_ydoc_free(&vd);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    /* errors in the value point at the --set argument: the document owns its name */
    char **names = realloc(doc->set_names, (doc->nset + 1) * sizeof *names);
    if (!names) {
        node_free(val);
        cl_ydoc_free(&vd);
        return cl_fail(err, CL_ENOMEM, "out of memory");
    }
    doc->set_names = names;
    doc->set_names[doc->nset] = vd.file;
    vd.file = NULL;
    retarget(val, doc->set_names[doc->nset++]);
    cl_ydoc_free(&vd);
    return put_at_path(doc, path, val, err);
}
