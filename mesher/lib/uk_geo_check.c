#include "uk_geo_check.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "uk_error.h"

/* The words of gmsh's .geo grammar (its Command rule and keywords) that leave
 * the geometry: what they do, for the message. */
static const struct {
    const char *word;
    const char *does;
} refused[] = {
    {"System", "runs a shell command"},
    {"SystemCall", "runs a shell command"},
    {"NonBlockingSystemCall", "runs a shell command"},
    {"OnelabRun", "starts a ONELAB client program"},
    {"Exit", "ends the program"},
    {"Abort", "ends the program"},
    {"Sleep", "waits"},
    {"Print", "writes a file"},
    {"Save", "writes a file"},
    {"CreateDir", "makes a folder"},
};

enum { MAX_DEPTH = 16 };

typedef struct {
    const char *text, *p, *file;
    int line;
} lexer;

static void skip_blank(lexer *lx)
{
    for (;;) {
        const char *p = lx->p;
        if (*p == '\n') {
            lx->line++;
            lx->p++;
        } else if (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\f') {
            lx->p++;
        } else if (p[0] == '/' && p[1] == '/') {
            while (*lx->p && *lx->p != '\n') lx->p++;
        } else if (p[0] == '/' && p[1] == '*') {
            lx->p += 2;
            while (*lx->p && !(lx->p[0] == '*' && lx->p[1] == '/')) {
                if (*lx->p == '\n') lx->line++;
                lx->p++;
            }
            if (*lx->p) lx->p += 2;
        } else {
            return;
        }
    }
}

/* A string literal at lx->p (after its opening quote): its text into out. */
static void read_string(lexer *lx, char quote, char *out, size_t cap)
{
    size_t n = 0;
    while (*lx->p && *lx->p != quote) {
        if (*lx->p == '\n') lx->line++;
        if (n + 1 < cap) out[n++] = *lx->p;
        lx->p++;
    }
    if (*lx->p) lx->p++;
    out[n] = '\0';
}

static int is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
static int is_alnum(char c) { return is_alpha(c) || (c >= '0' && c <= '9'); }

static int check_file(const char *path, int depth);

/* The file named after Include or Merge, relative to the including file's folder. */
static int follow(lexer *lx, const char *word, int depth)
{
    skip_blank(lx);
    if (*lx->p != '"' && *lx->p != '\'')
        return UK_ERROR(UK_ERR_INPUT, "%s:%d: %s of a computed file name: a tank .geo may only %s a file named by "
                        "a plain string (docs/geometries.md)", lx->file, lx->line, word, word);
    char name[1024], full[2048];
    char quote = *lx->p++;
    read_string(lx, quote, name, sizeof name);
    size_t n = strlen(name);
    /* gmsh merges other formats (STEP, BREP, .msh) as data; only .geo files are scripts */
    if (strcmp(word, "Merge") == 0 && !(n >= 4 && strcmp(name + n - 4, ".geo") == 0)) return UK_OK;
    const char *slash = strrchr(lx->file, '/');
    if (name[0] == '/' || !slash)
        snprintf(full, sizeof full, "%s", name);
    else
        snprintf(full, sizeof full, "%.*s/%s", (int)(slash - lx->file), lx->file, name);
    int status = check_file(full, depth + 1);
    if (status != UK_OK && status != UK_ERR_INPUT) uk_error_prefix("%s:%d: %s", lx->file, lx->line, word);
    return status;
}

static int check_text(lexer *lx, int depth)
{
    for (;;) {
        skip_blank(lx);
        char c = *lx->p;
        if (!c) return UK_OK;
        if (c == '"' || c == '\'') {
            char skip[8];
            lx->p++;
            read_string(lx, c, skip, sizeof skip);
            continue;
        }
        if (!is_alpha(c)) {
            lx->p++;
            continue;
        }
        const char *start = lx->p;
        while (is_alnum(*lx->p)) lx->p++;
        size_t n = (size_t)(lx->p - start);
        /* an option's category or name ("Print.Width", "Mesh.SaveAll") is no statement */
        if (*lx->p == '.' || (start > lx->text && start[-1] == '.')) continue;
        for (size_t k = 0; k < sizeof refused / sizeof *refused; k++)
            if (strlen(refused[k].word) == n && strncmp(start, refused[k].word, n) == 0)
                return UK_ERROR(UK_ERR_INPUT, "%s:%d: %s %s; a tank .geo may only describe geometry "
                                "(docs/geometries.md)", lx->file, lx->line, refused[k].word, refused[k].does);
        if (n == 6 && strncmp(start, "Printf", 6) == 0) {
            /* Printf("...", ...) > "file" and >> "file" write files */
            skip_blank(lx);
            int level = 0;
            while (*lx->p) {
                if (*lx->p == '"' || *lx->p == '\'') {
                    char q = *lx->p++, skip[8];
                    read_string(lx, q, skip, sizeof skip);
                    continue;
                }
                if (*lx->p == '\n') lx->line++;
                if (*lx->p == '(') level++;
                if (*lx->p == ')' && --level <= 0) {
                    lx->p++;
                    break;
                }
                lx->p++;
            }
            skip_blank(lx);
            if (*lx->p == '>')
                return UK_ERROR(UK_ERR_INPUT, "%s:%d: Printf to a file writes a file; a tank .geo may only "
                                "describe geometry (docs/geometries.md)", lx->file, lx->line);
            continue;
        }
        if ((n == 7 && strncmp(start, "Include", 7) == 0) || (n == 5 && strncmp(start, "Merge", 5) == 0) ||
            (n == 20 && strncmp(start, "MergeWithBoundingBox", 20) == 0)) {
            char word[24];
            snprintf(word, sizeof word, "%.*s", (int)n, start);
            UK_CALL(follow(lx, word, depth));
        }
    }
}

static int read_all(const char *path, char **out)
{
    FILE *f = fopen(path, "rb");
    if (!f) return UK_ERROR(UK_ERR_IO, "cannot open %s: %s", path, strerror(errno));
    size_t cap = 8192, n = 0, got;
    char *buf = malloc(cap);
    while (buf && (got = fread(buf + n, 1, cap - n - 1, f)) > 0) {
        n += got;
        if (cap - n < 2) {
            char *b = realloc(buf, 2 * cap);
            if (!b) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = b;
            cap *= 2;
        }
    }
    int failed = ferror(f);
    fclose(f);
    if (!buf) return UK_ERROR(UK_ERR_NOMEM, "out of memory reading %s", path);
    if (failed) {
        free(buf);
        return UK_ERROR(UK_ERR_IO, "cannot read %s", path);
    }
    buf[n] = '\0';
    *out = buf;
    return UK_OK;
}

static int check_file(const char *path, int depth)
{
    if (depth > MAX_DEPTH)
        return UK_ERROR(UK_ERR_INPUT, "%s: Includes nested more than %d deep (an Include cycle?)", path, MAX_DEPTH);
    char *text = NULL;
    UK_CALL(read_all(path, &text));
    lexer lx = {text, text, path, 1};
    int status = check_text(&lx, depth);
    free(text);
    return status;
}

int uk_geo_check(const char *path)
{
    UK_CHECK(path && *path, UK_ERR_INPUT, "uk_geo_check: no file given");
    return check_file(path, 0);
}
