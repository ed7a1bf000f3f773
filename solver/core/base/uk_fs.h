/* uk_fs — small file-system helpers shared by the programs. */
#ifndef UK_FS_H
#define UK_FS_H

#include <stdio.h>

/* Create folder `dir` and its parents (like mkdir -p).  The folders it
 * creates are remembered, for uk_fs_remove_created. */
int uk_fs_mkdirs(const char *dir);

/* Remove the folders uk_fs_mkdirs created in this process, newest first, each
 * only if empty (rmdir): a program that fails leaves no empty output folder
 * behind, and never removes what it did not create. */
void uk_fs_remove_created(void);

/* Create the folder that will hold file `path` (nothing for a bare file name). */
int uk_fs_mkdirs_for(const char *path);

/* Write a file atomically: uk_fs_tmp_open opens "<path>.tmp" for writing
 * (*tmp gets its name, to pass on); uk_fs_tmp_commit closes it and renames it
 * to <path>, or removes it when writing failed.  Both free *tmp on failure;
 * commit frees it always.  UK_ERR_IO naming <path>. */
int uk_fs_tmp_open(const char *path, FILE **f, char **tmp);
int uk_fs_tmp_commit(const char *path, FILE *f, char *tmp);

/* An exclusive lock on output `path`: the lock file "<path>.lock" (holding
 * this process's id), locked with flock.  UK_ERR_IO naming the file and the
 * holder when another process has it: two runs never write one output.
 * *fd receives the lock (release with uk_fs_unlock). */
int uk_fs_lock(const char *path, int *fd);

/* Remove the lock file and release the lock (fd < 0: nothing). */
void uk_fs_unlock(const char *path, int *fd);

#endif
