#include "uk_fs.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "uk_error.h"

int uk_fs_mkdirs(const char *dir)
{
    char buf[4096];
    UK_CHECK(strlen(dir) < sizeof buf, UK_ERR_INPUT, "%s: path too long", dir);
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; ; p++) {
        if (*p != '/' && *p != '\0') continue;
        char saved = *p;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            return UK_ERROR(UK_ERR_IO, "%s: cannot create the folder: %s", buf, strerror(errno));
        struct stat st;
        if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode))
            return UK_ERROR(UK_ERR_IO, "%s: exists and is not a folder", buf);
        *p = saved;
        if (saved == '\0') break;
    }
    return UK_OK;
}

int uk_fs_mkdirs_for(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash || slash == path) return UK_OK;
    char buf[4096];
    UK_CHECK((size_t)(slash - path) < sizeof buf, UK_ERR_INPUT, "%s: path too long", path);
    snprintf(buf, sizeof buf, "%.*s", (int)(slash - path), path);
    return uk_fs_mkdirs(buf);
}

int uk_fs_tmp_open(const char *path, FILE **f, char **tmp)
{
    size_t n = strlen(path) + 5;
    *f = NULL;
    UK_CHECK(*tmp = malloc(n), UK_ERR_NOMEM, "out of memory");
    snprintf(*tmp, n, "%s.tmp", path);
    if (!(*f = fopen(*tmp, "w"))) {
        int e = errno;
        free(*tmp);
        *tmp = NULL;
        return UK_ERROR(UK_ERR_IO, "%s: cannot write: %s", path, strerror(e));
    }
    return UK_OK;
}

int uk_fs_tmp_commit(const char *path, FILE *f, char *tmp)
{
    int failed = ferror(f);
    failed |= fclose(f) != 0;
    if (failed || rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        free(tmp);
        return UK_ERROR(UK_ERR_IO, "%s: cannot write: %s", path, strerror(e ? e : EIO));
    }
    free(tmp);
    return UK_OK;
}
