/* ytree.h: a YAML document as a tree that remembers where every node came
 * from (file, 1-based line and column), so decoders can point at the exact
 * place of a mistake. Built from libyaml's event stream. Anchors and aliases
 * are refused (a scene should read the same to a person as to the program),
 * and so are duplicate keys. */
#ifndef CL_YTREE_H
#define CL_YTREE_H
#include "../core/error.h"
#include <stddef.h>

typedef enum { CL_Y_SCALAR, CL_Y_SEQ, CL_Y_MAP } cl_ykind;

typedef struct cl_ynode {
    cl_ykind kind;
    char *text; /* scalar text */
    int plain; /* scalar was unquoted */
    const char *file; /* owned by the tree's root */
    int line, column;
    size_t n; /* children: items, or keys and values */
    char **keys; /* map keys */
    int *key_line, *key_column;
    struct cl_ynode **items; /* seq items or map values */
    int placed; /* put at its path by cl_ydoc_set or cl_ydoc_set_node (as are the maps made on
                   the way there): the place to point at about its key, whose line in the map
                   is another file's */
} cl_ynode;

/* Limits on what the reader accepts: the size of one file and the depth
 * of nested lists and maps (the tree is built recursively). */
#define CL_YAML_MAX_BYTES (16u << 20)
#define CL_YAML_MAX_DEPTH 64

typedef struct cl_ydoc {
    char *file;
    char *text; /* the text read, kept for error context */
    size_t len;
    cl_ynode *root; /* NULL for an empty document */
    char **set_names; /* "--set key.path": where overridden values came from */
    size_t nset;
} cl_ydoc;

int cl_ydoc_load_file(cl_ydoc *doc, const char *path, cl_error *err);
int cl_ydoc_load_string(cl_ydoc *doc, const char *text, const char *name, cl_error *err);
void cl_ydoc_free(cl_ydoc *doc);
/* Copies into err->context the text of the line err points at, when it is
 * a line of doc (the message printer shows it without reading the file
 * again: the input may be a pipe). */
void cl_ydoc_error_context(const cl_ydoc *doc, cl_error *err);

/* The value under key in a map, or NULL. */
cl_ynode *cl_ymap_get(const cl_ynode *map, const char *key);
/* Parses `text` as a YAML value and puts it at the dotted path, creating
 * maps on the way: the `--set key.path=value` of the command line. Errors
 * about the value are placed at the file "--set key.path=value" (no line:
 * the value is one argument). */
int cl_ydoc_set(cl_ydoc *doc, const char *path, const char *text, cl_error *err);
/* The same with a copy of a node from another tree (which must outlive doc:
 * the copy keeps pointing at its file name, so errors point at it). */
int cl_ydoc_set_node(cl_ydoc *doc, const char *path, const cl_ynode *value, cl_error *err);
/* A deep copy of a tree, sharing file names with the original. */
cl_ynode *cl_ynode_copy(const cl_ynode *n);
void cl_ynode_free(cl_ynode *n);
#endif
