/* options.c: argv against a command's option table (options.h). */
#include "options.h"
#include "../input/units.h"
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void cli_list_free(cli_list *l)
{
    free(l->v);
    l->v = NULL;
    l->n = 0;
}

static int list_push(cli_list *l, const char *s)
{
    const char **v = realloc(l->v, (l->n + 1) * sizeof *v);
    if (!v) return -1;
    v[l->n++] = s;
    l->v = v;
    return 0;
}

/* "colony run: <message>\n" on f; returns 2, the exit status of a usage error */
static int say(FILE *f, const cli_spec *s, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int say(FILE *f, const cli_spec *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(f, "%s: ", s->command);
    vfprintf(f, fmt, ap);
    fputc('\n', f);
    va_end(ap);
    return 2;
}

/* ---- suggestions ---- */

/* Levenshtein distance, capped: anything over 3 reads as 4 */
static int distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63 || (la > lb ? la - lb : lb - la) > 3) return 4;
    int row[64];
    for (size_t j = 0; j <= lb; j++) row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int up = row[j], best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best) best = up + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            diag = up;
            row[j] = best;
        }
    }
    return row[lb] > 3 ? 4 : row[lb];
}

/* near enough: a prefix of three or more letters, or a typo or two */
static int near(const char *got, const char *name)
{
    size_t l = strlen(got);
    if (l >= 3 && !strncmp(got, name, l)) return 1;
    int d = distance(got, name);
    return d <= 2 && (size_t)d * 2 <= strlen(name);
}

const char *cli_nearest(const char *got, const char *const *names)
{
    const char *best = NULL;
    int bd = 5;
    for (size_t k = 0; names[k]; k++) {
        int d = distance(got, names[k]);
        if (near(got, names[k]) && d < bd) {
            best = names[k];
            bd = d;
        }
    }
    return best;
}

void cli_unknown(FILE *f, const char *command, const char *what, const char *got,
                 const char *const *names)
{
    const char *hint = cli_nearest(got, names);
    size_t n = 0;
    while (names[n]) n++;
    fprintf(f, "%s: unknown %s '%s'", command, what, got);
    if (hint) fprintf(f, ": did you mean '%s'?", hint);
    if (n > 6) {
        fprintf(f, " (see %s --help)\n", command);
        return;
    }
    fprintf(f, " (expected ");
    for (size_t k = 0; k < n; k++)
        fprintf(f, "%s%s", k == 0 ? "" : k + 1 < n ? ", " : " or ", names[k]);
    fprintf(f, ")\n");
}

static int unknown_option(const cli_spec *s, const char *arg, FILE *f)
{
    const char *got = arg[1] == '-' ? arg + 2 : arg + 1, *best = NULL;
    size_t len = strcspn(got, "=");
    char name[64];
    snprintf(name, sizeof name, "%.*s", (int)(len < 63 ? len : 63), got);
    int bd = 5;
    for (const cli_option *o = s->opts; o && o->name; o++) {
        int d = distance(name, o->name);
        if (near(name, o->name) && d < bd) {
            best = o->name;
            bd = d;
        }
    }
    fprintf(f, "%s: unknown option '%.*s'", s->command, (int)(got - arg + len), arg);
    if (best) fprintf(f, ": did you mean --%s?", best);
    fprintf(f, " (see %s --help)\n", s->command);
    return 2;
}

/* ---- values ---- */

static const char *meta_of(const cli_option *o)
{
    if (o->meta) return o->meta;
    return o->kind == CLI_CHOICE ? o->choices : "VALUE";
}

/* "table, csv or json" from "table|csv|json" */
static void choice_words(const char *choices, char *out, size_t size)
{
    size_t n = 0, bars = 0;
    for (const char *c = choices; *c; c++) bars += *c == '|';
    out[0] = 0;
    for (const char *c = choices; *c && n + 8 < size; c++) {
        if (*c != '|') {
            out[n++] = *c;
            continue;
        }
        const char *sep = --bars ? ", " : " or ";
        n += (size_t)snprintf(out + n, size - n, "%s", sep);
    }
    out[n] = 0;
}

static int choice_index(const char *choices, const char *v)
{
    size_t len = strlen(v);
    int k = 0;
    for (const char *c = choices;; k++) {
        size_t w = strcspn(c, "|");
        if (w == len && !strncmp(c, v, len)) return k;
        if (!c[w]) return -1;
        c += w + 1;
    }
}

static void expects_of(const cli_option *o, char *out, size_t size)
{
    char words[256];
    switch (o->kind) {
        case CLI_PATH: snprintf(out, size, "a path"); break;
        case CLI_DOUBLE: snprintf(out, size, "a number"); break;
        case CLI_CHOICE:
            choice_words(o->choices, words, sizeof words);
            snprintf(out, size, "%s", words);
            break;
        case CLI_QUANTITY:
            snprintf(out, size, "%s such as '%s'", cl_dim_name((cl_dim)o->dim),
                     cl_dim_example((cl_dim)o->dim));
            break;
        case CLI_INT:
            if (o->max > o->min) snprintf(out, size, "an integer from %ld to %ld", o->min, o->max);
            else if (o->min == 1) snprintf(out, size, "a positive integer");
            else snprintf(out, size, "an integer >= %ld", o->min);
            break;
        default: snprintf(out, size, "%s", o->expects ? o->expects : meta_of(o)); break;
    }
}

static int whole(const cli_option *o, const char *v, long *out)
{
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    if (end == v || *end || errno) return -1;
    if (x < o->min || (o->max > o->min && x > o->max)) return -1;
    *out = x;
    return 0;
}

static int number(const char *v, double *out)
{
    char *end;
    double x = strtod(v, &end);
    if (end == v || *end || !isfinite(x)) return -1;
    *out = x;
    return 0;
}

static int text(const cli_option *o, const char *v)
{
    if (o->kind == CLI_PATH && !*v) return -1;
    if (o->list) return list_push(o->list, v) ? -2 : 0;
    *o->str = v;
    return 0;
}

/* stores v; 0, or -1 with why (may stay empty) when v is not what o takes, -2 out of memory */
static int store(const cli_option *o, const char *v, char *why, size_t size)
{
    double x;
    long n;
    int k;
    switch (o->kind) {
        case CLI_STRING:
        case CLI_PATH: return text(o, v);
        case CLI_INT:
            if (whole(o, v, &n)) return -1;
            *o->num = n;
            return 0;
        case CLI_DOUBLE:
            if (number(v, &x)) return -1;
            *o->real = x;
            return 0;
        case CLI_CHOICE:
            if ((k = choice_index(o->choices, v)) < 0) return -1;
            *o->flag = k;
            return 0;
        case CLI_QUANTITY: return cl_parse_quantity(v, (cl_dim)o->dim, o->real, why, size) ? -1 : 0;
        case CLI_CUSTOM: return o->parse(v, o->dest, why, size) ? -1 : 0;
        default: return -1;
    }
}

static int set_value(const cli_spec *s, const cli_option *o, const char *shown, const char *v,
                     FILE *f)
{
    char why[300] = "", expects[300];
    int rc = store(o, v, why, sizeof why);
    if (rc == 0) return CLI_GO;
    if (rc == -2) return say(f, s, "out of memory");
    if (o->kind == CLI_QUANTITY && why[0]) return say(f, s, "%s got '%s': %s", shown, v, why);
    expects_of(o, expects, sizeof expects);
    return say(f, s, "%s expects %s, got '%s'%s%s", shown, expects, v, why[0] ? ": " : "", why);
}

/* ---- argv ---- */

static const cli_option *find(const cli_spec *s, const char *name, size_t len, char letter)
{
    for (const cli_option *o = s->opts; o && o->name; o++) {
        if (letter && o->letter == letter) return o;
        if (!letter && strlen(o->name) == len && !strncmp(o->name, name, len)) return o;
    }
    return NULL;
}

/* --watch, --watch=V, or --watch V when V reads as a positive number */
static int optional_value(const cli_option *o, int argc, char **argv, int *i)
{
    double x;
    if (o->flag) *o->flag = 1;
    if (*i + 1 < argc && !number(argv[*i + 1], &x) && x > 0) {
        *o->real = x;
        ++*i;
    }
    return CLI_GO;
}

static int option(const cli_spec *s, int argc, char **argv, int *i, FILE *f)
{
    const char *a = argv[*i], *value = NULL;
    const cli_option *o;
    char shown[80];
    if (a[1] == '-') {
        const char *eq = strchr(a + 2, '=');
        size_t len = eq ? (size_t)(eq - a - 2) : strlen(a + 2);
        o = find(s, a + 2, len, 0);
        if (eq) value = eq + 1;
        snprintf(shown, sizeof shown, "--%s", o ? o->name : "");
    } else {
        o = find(s, NULL, 0, a[1]);
        if (a[2]) value = a + 2;
        snprintf(shown, sizeof shown, "-%c", a[1]);
    }
    if (!o) return unknown_option(s, a, f);
    if (o->kind == CLI_FLAG) {
        if (value) return say(f, s, "%s takes no value, got '%s'", shown, a);
        *o->flag = 1;
        return CLI_GO;
    }
    if (!value && o->optional) return optional_value(o, argc, argv, i);
    if (!value) {
        if (*i + 1 >= argc) return say(f, s, "%s needs a value: %s %s", shown, shown, meta_of(o));
        value = argv[++*i];
    }
    if (o->optional && o->flag) *o->flag = 1;
    return set_value(s, o, shown, value, f);
}

static int operand(const cli_spec *s, const char *a, cli_list *ops, FILE *f)
{
    if (s->most >= 0 && (int)ops->n >= s->most)
        return say(f, s, "unexpected argument '%s' (see %s --help)", a, s->command);
    return list_push(ops, a) ? say(f, s, "out of memory") : CLI_GO;
}

static void free_lists(const cli_spec *s)
{
    for (const cli_option *o = s->opts; o && o->name; o++)
        if (o->list) cli_list_free(o->list);
}

int cli_parse(const cli_spec *s, int argc, char **argv, cli_list *ops, FILE *err)
{
    FILE *f = err ? err : stderr;
    int rc = CLI_GO, only_operands = 0;
    cli_list mine = {0};
    if (!ops) ops = &mine;
    ops->v = NULL;
    ops->n = 0;
    for (int i = 1; i < argc && rc == CLI_GO; i++) {
        const char *a = argv[i];
        if (only_operands || a[0] != '-' || !a[1]) {
            rc = operand(s, a, ops, f);
            only_operands |= s->stop_at_operand;
        } else if (!strcmp(a, "--")) only_operands = 1;
        else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            cli_help(s, stdout);
            rc = 0;
        } else rc = option(s, argc, argv, &i, f);
    }
    if (rc == CLI_GO && (int)ops->n < s->need)
        rc = say(f, s, "missing %s (see %s --help)", s->operands, s->command);
    if (rc != CLI_GO) free_lists(s);
    if (rc == CLI_GO && ops == &mine && s->one && mine.n) *s->one = mine.v[0];
    if (rc != CLI_GO || ops == &mine) cli_list_free(ops);
    return rc;
}

/* ---- help ---- */

/* "[-j N]", "[--format table|csv|json]", "[--set key=value ...]", "[--watch [SECONDS]]" */
static void usage_word(const cli_option *o, char *out, size_t size)
{
    char name[80];
    if (o->letter) snprintf(name, sizeof name, "-%c", o->letter);
    else snprintf(name, sizeof name, "--%s", o->name);
    if (o->kind == CLI_FLAG) snprintf(out, size, "[%s]", name);
    else if (o->optional) snprintf(out, size, "[%s [%s]]", name, meta_of(o));
    else snprintf(out, size, "[%s %s%s]", name, meta_of(o), o->list ? " ..." : "");
}

static void usage(const cli_spec *s, FILE *f)
{
    int col = fprintf(f, "usage: %s", s->command), indent = col + 1;
    if (s->operands && !s->stop_at_operand) col += fprintf(f, " %s", s->operands);
    for (const cli_option *o = s->opts; o && o->name; o++) {
        char w[200];
        usage_word(o, w, sizeof w);
        if (col + 1 + (int)strlen(w) > 100) col = fprintf(f, "\n%*s", indent - 1, "") - 1;
        col += fprintf(f, " %s", w);
    }
    if (s->operands && s->stop_at_operand)
        fprintf(f, " %s", s->operands); /* options first, then the command */
    fputc('\n', f);
}

static void option_help(const cli_option *o, FILE *f)
{
    char left[200];
    int n;
    if (o->letter) n = snprintf(left, sizeof left, "  -%c, --%s", o->letter, o->name);
    else n = snprintf(left, sizeof left, "      --%s", o->name);
    if (o->kind != CLI_FLAG)
        snprintf(left + n, sizeof left - (size_t)n, o->optional ? " [%s]" : " %s", meta_of(o));
    const char *h = o->help ? o->help : "";
    int first = 1;
    do {
        size_t len = strcspn(h, "\n");
        if (first && strlen(left) < 26) fprintf(f, "%-26s%.*s\n", left, (int)len, h);
        else if (first) fprintf(f, "%s\n%26s%.*s\n", left, "", (int)len, h);
        else fprintf(f, "%26s%.*s\n", "", (int)len, h);
        first = 0;
        h += len + (h[len] == '\n');
    } while (*h);
}

void cli_help(const cli_spec *s, FILE *f)
{
    usage(s, f);
    if (s->about) { /* with or without its last newline */
        size_t n = strlen(s->about);
        fprintf(f, "\n%.*s\n", (int)(n && s->about[n - 1] == '\n' ? n - 1 : n), s->about);
    }
    fprintf(f, "\noptions:\n");
    for (const cli_option *o = s->opts; o && o->name; o++) option_help(o, f);
    fprintf(f, "%-26s%s\n", "  -h, --help", "print this help");
    if (s->more_help) s->more_help(f);
    if (!s->example) return;
    fprintf(f, "\n%s:\n", strchr(s->example, '\n') ? "examples" : "example");
    for (const char *e = s->example; *e;) {
        size_t len = strcspn(e, "\n");
        fprintf(f, "  %.*s\n", (int)len, e);
        e += len + (e[len] == '\n');
    }
}
