#include "uk_study_run.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "uk_error.h"
#include "uk_fs.h"
#include "uk_study_text.h"

#define PATH_LEN 4096

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (!buf) break;
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) break;
        if (n + 1 >= cap) {
            char *grown = realloc(buf, cap *= 2);
            if (!grown) free(buf);
            buf = grown;
        }
    }
    fclose(f);
    if (buf) buf[n] = '\0';
    return buf;
}

/* Write `text` to `path` through "<path>.tmp" and a rename, unless it already holds it. */
static int put(const char *path, const char *text)
{
    char *old = slurp(path);
    int same = old && !strcmp(old, text);
    free(old);
    if (same) return UK_OK;
    FILE *f;
    char *tmp;
    UK_CALL(uk_fs_tmp_open(path, &f, &tmp));
    fputs(text, f);
    return uk_fs_tmp_commit(path, f, tmp);
}

/* The study file's path for a comment line of a written file: its line breaks
 * as '?' (one in the path wrote Makefile rules and scene keys). */
static char *comment_path(const uk_study *s)
{
    char *p = strdup(uk_study_file(s));
    for (char *q = p; q && *q; q++)
        if (*q == '\n' || *q == '\r') *q = '?';
    return p;
}

static int make_list(const uk_study *s, uk_text *t)
{
    for (size_t c = 0; c < uk_study_n_cases(s); c++) UK_CALL(uk_text_add(t, "%s\n", uk_study_case_at(s, c)->name));
    return UK_OK;
}

static int make_values(const uk_study *s, uk_text *t)
{
    UK_CALL(uk_text_add(t, "case"));
    for (size_t k = 0; k < uk_study_n_columns(s); k++) UK_CALL(uk_text_add(t, "\t%s", uk_study_column(s, k)));
    UK_CALL(uk_text_add(t, "\n"));
    for (size_t c = 0; c < uk_study_n_cases(s); c++) {
        UK_CALL(uk_text_add(t, "%s", uk_study_case_at(s, c)->name));
        for (size_t k = 0; k < uk_study_n_columns(s); k++) {
            UK_CALL(uk_text_add(t, "\t"));
            size_t from = t->n;
            UK_CALL(uk_text_add(t, "%s", uk_study_value(s, c, k))); /* whole: a long value was cut at 511 characters */
            for (char *p = t->s + from; *p; p++)
                if (*p == '\t' || *p == '\n' || *p == '\r') *p = ' ';
        }
        UK_CALL(uk_text_add(t, "\n"));
    }
    return UK_OK;
}

static int make_makefile(const uk_study *s, const char *bin, uk_text *t)
{
    char *file = comment_path(s);
    UK_CHECK(file, UK_ERR_NOMEM, "out of memory");
    int st = uk_text_add(t,
                "# Written by ukiyane-study from %s: each case's mesh -> solve -> post chain as\n"
                "# file targets (docs/studies.md).  make -f THIS [-j N] [-k] [all | CASE...] from any folder;\n"
                "# `make -f THIS CASE` runs case CASE alone (a Slurm array task runs just that).\n"
                "O := $(patsubst %%/,%%,$(dir $(abspath $(lastword $(MAKEFILE_LIST)))))\n"
                "C := $(O)/cases\n"
                "BIN := %s\n"
                ".DELETE_ON_ERROR:\n"
                ".SECONDARY:\n"
                ".SUFFIXES:\n",
                file, bin);
    free(file);
    UK_CALL(st);
    UK_CALL(uk_text_add(t, ".PHONY: all"));
    for (size_t c = 0; c < uk_study_n_cases(s); c++) UK_CALL(uk_text_add(t, " %s", uk_study_case_at(s, c)->name));
    UK_CALL(uk_text_add(t, "\nall:"));
    for (size_t c = 0; c < uk_study_n_cases(s); c++) UK_CALL(uk_text_add(t, " %s", uk_study_case_at(s, c)->name));
    UK_CALL(uk_text_add(t, "\n"));
    for (size_t c = 0; c < uk_study_n_cases(s); c++)
        UK_CALL(uk_text_add(t, "%s: $(C)/%s/case.done\n", uk_study_case_at(s, c)->name, uk_study_case_at(s, c)->name));
    UK_CALL(uk_text_add(t,
                "$(C)/%%/mesh.h5: $(C)/%%/scene.yaml\n"
                "\t@$(BIN)/ukiyane-study stage $(C)/$* mesh -- $(BIN)/ukiyane-mesh $< -o $@ --depfile $(C)/$*/mesh.d\n"
                "$(C)/%%/results.h5: $(C)/%%/mesh.h5\n"
                "\t@$(BIN)/ukiyane-study stage $(C)/$* solve -- $(BIN)/ukiyane-solve run $< -o $@\n"
                "$(C)/%%/case.done: $(C)/%%/results.h5\n"
                "\t@$(BIN)/ukiyane-study stage --last $(C)/$* post -- $(BIN)/ukiyane-post $< --out $(C)/$*\n"
                "# the files each scene reads (its records), from the mesher\n"
                "-include $(wildcard $(C)/*/mesh.d)\n"));
    return UK_OK;
}

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int dir_empty(const char *path)
{
    DIR *d = opendir(path);
    if (!d) return 0;
    struct dirent *e;
    int empty = 1;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) empty = 0;
    closedir(d);
    return empty;
}

/* The case files into folder `dir` (only_missing: those not there). */
static int write_cases(const uk_study *s, const char *dir, int only_missing)
{
    char path[PATH_LEN];
    for (size_t c = 0; c < uk_study_n_cases(s); c++) {
        const uk_study_case *cs = uk_study_case_at(s, c);
        snprintf(path, sizeof path, "%s/cases/%s/scene.yaml", dir, cs->name);
        if (only_missing && access(path, F_OK) == 0) continue;
        UK_CALL(uk_fs_mkdirs_for(path));
        char *file = comment_path(s);
        char *head = file ? malloc(strlen(cs->scene) + strlen(file) + strlen(cs->name) + 64) : NULL;
        if (head) sprintf(head, "# case %s of %s (written by ukiyane-study)\n%s", cs->name, file, cs->scene);
        free(file);
        UK_CHECK(head, UK_ERR_NOMEM, "out of memory");
        int st = put(path, head);
        free(head);
        UK_CALL(st);
    }
    return UK_OK;
}

/* OUT exists: it must be this study's (the same case names and scenes). */
static int check_same(const uk_study *s, const char *out, const char *list)
{
    char path[PATH_LEN];
    snprintf(path, sizeof path, "%s/cases.list", out);
    char *old = slurp(path);
    UK_CHECK(old, UK_ERR_INPUT, "%s: exists and is not a study's output folder (no cases.list); expected a new or empty "
             "folder, or the output of the same study", out);
    int same = !strcmp(old, list);
    free(old);
    UK_CHECK(same, UK_ERR_INPUT, "%s: made from another study (its cases.list differs from the cases of %s); expected "
             "the same cases: use another -o folder", out, uk_study_file(s));
    for (size_t c = 0; c < uk_study_n_cases(s); c++) {
        const uk_study_case *cs = uk_study_case_at(s, c);
        snprintf(path, sizeof path, "%s/cases/%s/scene.yaml", out, cs->name);
        char *scene = slurp(path);
        const char *body = scene ? strchr(scene, '\n') : NULL;
        int ok = !scene || (body && !strcmp(body + 1, cs->scene)); /* a removed case folder is written again */
        free(scene);
        UK_CHECK(ok, UK_ERR_INPUT, "%s: case %s's scene differs from the one %s makes now (another study, or an edited "
                 "base scene or study); expected the same cases: use another -o folder", path, cs->name,
                 uk_study_file(s));
    }
    return UK_OK;
}

int uk_study_write(const uk_study *s, const char *out, const char *bin_dir)
{
    int status = UK_OK;
    uk_text list = {0}, values = {0}, mk = {0};
    char tmp[PATH_LEN] = "", path[PATH_LEN];
    /* the Makefile names OUT by its absolute path: the current folder's too */
    char cwd[PATH_LEN] = "";
    if (out[0] != '/') UK_CHECK(getcwd(cwd, sizeof cwd), UK_ERR_IO, "cannot read the current folder: %s", strerror(errno));
    UK_CHECK(!strpbrk(out, " \t\n$%:#\\'\"") && !strpbrk(cwd, " \t\n$%:#\\'\""), UK_ERR_INPUT,
             "%s%s%s: expected an output folder without spaces, $, %%, :, #, quotes in its path (make cannot name it)",
             cwd, cwd[0] ? "/" : "", out);
    struct stat st;
    UK_CHECK(stat(out, &st) != 0 || S_ISDIR(st.st_mode), UK_ERR_INPUT, "%s: exists and is not a folder; expected a new "
             "or empty folder, or the output of the same study", out);
    UK_CHECK(!strpbrk(bin_dir, " \t\n$%:#\\'\""), UK_ERR_INPUT, "%s: the programs' folder has a space or a character "
             "make cannot name; install them elsewhere", bin_dir);
    UK_CALL_GOTO(make_list(s, &list));
    UK_CALL_GOTO(make_values(s, &values));
    UK_CALL_GOTO(make_makefile(s, bin_dir, &mk));
    int fresh = !is_dir(out) || dir_empty(out);
    if (!fresh) {
        UK_CALL_GOTO(check_same(s, out, list.s)); /* the same cases: their files stay as they are */
        UK_CALL_GOTO(write_cases(s, out, 1));
        snprintf(path, sizeof path, "%s/values.tsv", out);
        UK_CALL_GOTO(put(path, values.s));
        snprintf(path, sizeof path, "%s/Makefile", out);
        UK_CALL_GOTO(put(path, mk.s));
        goto cleanup;
    }
    size_t n = strlen(out);
    while (n > 1 && out[n - 1] == '/') n--;
    snprintf(tmp, sizeof tmp, "%.*s.tmp.%ld", (int)n, out, (long)getpid());
    UK_CALL_GOTO(uk_fs_mkdirs(tmp));
    UK_CALL_GOTO(write_cases(s, tmp, 0));
    snprintf(path, sizeof path, "%s/cases.list", tmp);
    UK_CALL_GOTO(put(path, list.s));
    snprintf(path, sizeof path, "%s/values.tsv", tmp);
    UK_CALL_GOTO(put(path, values.s));
    snprintf(path, sizeof path, "%s/Makefile", tmp);
    UK_CALL_GOTO(put(path, mk.s));
    UK_CHECK_GOTO(rename(tmp, out) == 0, UK_ERR_IO, "%s: cannot rename %s to it: %s", out, tmp, strerror(errno));
    tmp[0] = '\0';
cleanup:
    if (tmp[0]) { /* a failed write leaves nothing */
        char cmd[PATH_LEN + 32];
        for (size_t c = 0; c < uk_study_n_cases(s); c++) {
            snprintf(cmd, sizeof cmd, "%s/cases/%s/scene.yaml", tmp, uk_study_case_at(s, c)->name);
            remove(cmd);
            snprintf(cmd, sizeof cmd, "%s/cases/%s", tmp, uk_study_case_at(s, c)->name);
            rmdir(cmd);
        }
        static const char *files[] = {"cases.list", "values.tsv", "Makefile", "cases"};
        for (int i = 0; i < 4; i++) {
            snprintf(cmd, sizeof cmd, "%s/%s", tmp, files[i]);
            if (remove(cmd) != 0) rmdir(cmd);
        }
        rmdir(tmp);
        uk_fs_remove_created();
    }
    free(list.s);
    free(values.s);
    free(mk.s);
    return status;
}

int uk_study_read_cases(const char *out, char ***names, size_t *n)
{
    *names = NULL;
    *n = 0;
    char path[PATH_LEN], line[512];
    snprintf(path, sizeof path, "%s/cases.list", out);
    FILE *f = fopen(path, "r");
    UK_CHECK(f, UK_ERR_INPUT, "%s: cannot read (%s): expected the output folder of ukiyane-study run", path,
             strerror(errno));
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = '\0';
        if (!line[0]) continue;
        char **grown = realloc(*names, (*n + 1) * sizeof **names);
        if (!grown || !(grown[*n] = strdup(line))) {
            fclose(f);
            if (grown) *names = grown;
            uk_study_free_names(*names, *n);
            *names = NULL;
            *n = 0;
            return UK_ERROR(UK_ERR_NOMEM, "out of memory");
        }
        *names = grown;
        (*n)++;
    }
    fclose(f);
    return UK_OK;
}

void uk_study_free_names(char **names, size_t n)
{
    for (size_t i = 0; names && i < n; i++) free(names[i]);
    free(names);
}

const uk_study_backend *uk_study_backend_find(const char *name)
{
    if (!strcmp(name, "local")) return uk_study_backend_local();
    if (!strcmp(name, "slurm")) return uk_study_backend_slurm();
    uk_error_set(UK_ERR_INPUT, __FILE__, __LINE__, "--backend %s: expected local or slurm", name);
    return NULL;
}
