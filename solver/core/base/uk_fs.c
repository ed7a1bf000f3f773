#include "uk_fs.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "uk_error.h"

/* The folders this process created (programs create a few; more are not remembered). */
#define UK_FS_CREATED_MAX 32
static char *created[UK_FS_CREATED_MAX];
static size_t n_created;

void uk_fs_remove_created(void)
{
    while (n_created > 0) {
        char *d = created[--n_created];
        rmdir(d); /* fails, as it should, on a folder with anything in it */
        free(d);
    }
}

int uk_fs_mkdirs(const char *dir)
{
    char buf[4096];
    UK_CHECK(strlen(dir) < sizeof buf, UK_ERR_INPUT, "%s: path too long", dir);
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; ; p++) {
        if (*p != '/' && *p != '\0') continue;
        char saved = *p;
        *p = '\0';
        if (mkdir(buf, 0777) == 0) {
            if (n_created < UK_FS_CREATED_MAX && (created[n_created] = strdup(buf)) != NULL) n_created++;
        } else if (errno != EEXIST) {
            return UK_ERROR(UK_ERR_IO, "%s: cannot create the folder: %s", buf, strerror(errno));
        }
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

static void lock_name(const char *path, char *buf, size_t n) { snprintf(buf, n, "%s.lock", path); }

int uk_fs_lock(const char *path, int *fd)
{
    char name[4096];
    *fd = -1;
    UK_CHECK(strlen(path) + 6 < sizeof name, UK_ERR_INPUT, "%s: path too long", path);
    lock_name(path, name, sizeof name);
    for (int attempt = 0; attempt < 8; attempt++) {
        int f = open(name, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (f < 0) return UK_ERROR(UK_ERR_IO, "%s: cannot create the lock file %s: %s", path, name, strerror(errno));
        if (flock(f, LOCK_EX | LOCK_NB) != 0) {
            int e = errno;
            char holder[32] = "";
            ssize_t got = read(f, holder, sizeof holder - 1);
            holder[got > 0 ? got : 0] = '\0';
            holder[strcspn(holder, "\n")] = '\0';
            close(f);
            if (e == EWOULDBLOCK)
                return UK_ERROR(UK_ERR_IO, "%s is being written by another run (process %s holds %s); wait for it or "
                                "write elsewhere with -o", path, holder[0] ? holder : "?", name);
            return UK_ERROR(UK_ERR_IO, "%s: cannot lock %s: %s", path, name, strerror(e));
        }
        /* the holder before us may have removed the file between our open and our lock: lock the one in place */
        struct stat a, b;
        if (fstat(f, &a) == 0 && stat(name, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
            char pid[32];
            int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
            if (ftruncate(f, 0) != 0 || write(f, pid, (size_t)n) != n) {
                /* the lock holds without the process id in it */
            }
            *fd = f;
            return UK_OK;
        }
        close(f);
    }
    return UK_ERROR(UK_ERR_IO, "%s: cannot take the lock %s (it keeps being replaced)", path, name);
}

void uk_fs_unlock(const char *path, int *fd)
{
    if (!fd || *fd < 0) return;
    char name[4096];
    lock_name(path, name, sizeof name);
    unlink(name);
    close(*fd);
    *fd = -1;
}
